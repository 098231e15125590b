# pytest suite of the extension module, run with Blender's Python (/usr/bin/python3.11)
# against the module built into the add-on package of this build tree.
add_test(NAME python_bindings
  COMMAND ${STRATA_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_bindings PROPERTIES
  ENVIRONMENT "STRATA_CORE_MODULE=$<TARGET_FILE:_core>"
  TIMEOUT 600)

# The add-on's exporters and render job checked inside `blender -b` against
# Blender's own answers (world_to_camera_view, RNA values, a real RenderPass).
find_program(BLENDER_EXECUTABLE blender REQUIRED)
add_test(NAME addon_export
  COMMAND ${BLENDER_EXECUTABLE} -b --factory-startup --addons strata --python-exit-code 1
          --python ${CMAKE_CURRENT_SOURCE_DIR}/blender/check_addon.py --)
set_tests_properties(addon_export PROPERTIES
  ENVIRONMENT "BLENDER_USER_SCRIPTS=${CMAKE_BINARY_DIR}/blender_user_scripts"
  TIMEOUT 600
  LABELS blender
  RUN_SERIAL TRUE)

# Image textures, colour spaces, packed/missing images, folded constants and normal
# maps rendered through Blender (check_textures.py).
add_test(NAME addon_textures
  COMMAND ${BLENDER_EXECUTABLE} -b --factory-startup --addons strata --python-exit-code 1
          --python ${CMAKE_CURRENT_SOURCE_DIR}/blender/check_textures.py --)
set_tests_properties(addon_textures PROPERTIES
  ENVIRONMENT "BLENDER_USER_SCRIPTS=${CMAKE_BINARY_DIR}/blender_user_scripts"
  TIMEOUT 600
  LABELS blender
  RUN_SERIAL TRUE)
