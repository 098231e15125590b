# pytest suite of the extension module, run with Blender's Python (/usr/bin/python3.11)
# against the module built into the add-on package of this build tree.
add_test(NAME python_bindings
  COMMAND ${STRATA_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_bindings PROPERTIES
  ENVIRONMENT "STRATA_CORE_MODULE=$<TARGET_FILE:_core>"
  TIMEOUT 600)

# The add-on's exporters and render job checked inside `blender -b` against
# Blender's own answers (world_to_camera_view, RNA values, a real RenderPass): the
# unittest modules blender/test_addon_*.py, run by blender/run.py. addon_textures
# runs the image texture, colour space, folded constant and normal map tests
# (test_addon_textures.py), addon_export all the others.
find_program(BLENDER_EXECUTABLE blender REQUIRED)
foreach(case "export;--exclude;textures" "textures;textures")
  list(POP_FRONT case name)
  add_test(NAME addon_${name}
    COMMAND ${BLENDER_EXECUTABLE} -b --factory-startup --addons strata --python-exit-code 1
            --python ${CMAKE_CURRENT_SOURCE_DIR}/blender/run.py -- ${case})
  set_tests_properties(addon_${name} PROPERTIES
    ENVIRONMENT "BLENDER_USER_SCRIPTS=${CMAKE_BINARY_DIR}/blender_user_scripts"
    TIMEOUT 600
    LABELS blender
    RUN_SERIAL TRUE)
endforeach()
