# End-to-end tests inside `blender -b`: each test_<x>.py renders through Blender's
# render operator with the add-on of this build tree (BLENDER_USER_SCRIPTS points at
# ${CMAKE_BINARY_DIR}/blender_user_scripts, whose addons/strata is the assembled
# package) and fails with an exception, which --python-exit-code 1 turns into a
# non-zero exit status. Shared code: strata_test_utils.py.
find_program(BLENDER_EXECUTABLE blender REQUIRED)

# name, timeout in seconds (each is several times the test's run time on 2 cores)
set(strata_blender_tests
  cornell 300
  cycles_match 600
  materials 300
  anisotropic 300
  furnace 300
  determinism 300
  render_region 300
  time_limit 300
  broken_scene 300
  plain_render 300
  camera 300
  write_outputs 300
  pass_sum 300
  caustic 600
  custom_passes 300
  compositing 300
  hard_scale 300
  hard_mirror_sphere 300
  hard_glossy_furnace 300
  hard_rim_fresnel 300
  hard_degenerate 300
  hard_coplanar 300
  hard_grazing 300
  hard_thin_gap 300
  hard_terminator 300
  hard_terminator_shading 300
  hard_normalmap_furnace 300
  hard_normalmap_terminator 300
  rough_glass 300
  udim 300
  grey_image 300
  hostile_scene 300
  ray_visibility 300
  transparency 300
  filter_glossy 120
  glass_mirror_box 120
  shadow_catcher 300
  bench_light_passes 120
  leaf_cards 300
  shader_math 300
  shader_programs 300
  shader_color 300
  shader_vector 90
  shader_input 90
  shader_textures 300
  procedural_scenes 300
  program_emission 120)

while(strata_blender_tests)
  list(POP_FRONT strata_blender_tests name timeout)
  add_test(NAME blender_${name}
    COMMAND ${BLENDER_EXECUTABLE} -b --factory-startup --addons strata
            --python-exit-code 1 --python ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py --)
  set_tests_properties(blender_${name} PROPERTIES
    ENVIRONMENT "BLENDER_USER_SCRIPTS=${CMAKE_BINARY_DIR}/blender_user_scripts"
    TIMEOUT ${timeout}
    LABELS blender
    # Renders use 2 threads; two at once would only slow each other down.
    RUN_SERIAL TRUE)
endwhile()
