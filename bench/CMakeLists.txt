# Benchmarks against Cycles. bench/run.sh runs them in full; nothing is timed in
# CI. These tests check that the harnesses run end to end at a tiny size (--quick),
# and bench_quick also that Strata's relMSE estimate is within a factor 2 of the
# true relMSE at every rung;
# their tables, plots and reference cache go to this build folder, not the source
# tree.
find_program(BLENDER_EXECUTABLE blender REQUIRED)
set(bench_blender ${BLENDER_EXECUTABLE} -b --factory-startup --addons strata --python-exit-code 1)
add_test(NAME bench_quick
  COMMAND ${bench_blender} --python ${CMAKE_CURRENT_SOURCE_DIR}/compare_cycles.py --
          --quick --out ${CMAKE_CURRENT_BINARY_DIR}/results --cache ${CMAKE_CURRENT_BINARY_DIR}/cache
          --embree-limit $<TARGET_FILE:strata_embree_limit>)
add_test(NAME bench_adaptive_quick
  COMMAND ${bench_blender} --python ${CMAKE_CURRENT_SOURCE_DIR}/adaptive.py --
          --quick --out ${CMAKE_CURRENT_BINARY_DIR}/results --cache ${CMAKE_CURRENT_BINARY_DIR}/cache)
add_test(NAME bench_export_quick
  COMMAND ${bench_blender} --python ${CMAKE_CURRENT_SOURCE_DIR}/export_bvh.py --
          --quick --out ${CMAKE_CURRENT_BINARY_DIR}/results)
add_test(NAME bench_kernel_variants_quick
  COMMAND ${bench_blender} --python ${CMAKE_CURRENT_SOURCE_DIR}/kernel_variants.py --
          --quick --out ${CMAKE_CURRENT_BINARY_DIR}/results --embree-limit $<TARGET_FILE:strata_embree_limit>)
add_test(NAME bench_pass_cost_quick
  COMMAND ${bench_blender} --python ${CMAKE_CURRENT_SOURCE_DIR}/pass_cost.py --
          --quick --out ${CMAKE_CURRENT_BINARY_DIR}/results)
add_test(NAME bench_noise_bias_quick
  COMMAND ${bench_blender} --python ${CMAKE_CURRENT_SOURCE_DIR}/noise_and_bias.py --
          --quick --out ${CMAKE_CURRENT_BINARY_DIR}/results --cache ${CMAKE_CURRENT_BINARY_DIR}/cache)
set_tests_properties(bench_quick bench_adaptive_quick bench_export_quick bench_kernel_variants_quick
  bench_pass_cost_quick bench_noise_bias_quick PROPERTIES
  ENVIRONMENT "BLENDER_USER_SCRIPTS=${CMAKE_BINARY_DIR}/blender_user_scripts;STRATA_VERBOSE=1"
  TIMEOUT 600 LABELS bench RUN_SERIAL TRUE)

# The limit: raw Embree throughput for incoherent rays on a 1M-triangle scene
# (run by bench/run.sh; not a test).
add_executable(strata_embree_limit embree_limit.cpp)
target_link_libraries(strata_embree_limit PRIVATE strata_engine)
target_compile_options(strata_embree_limit PRIVATE ${STRATA_WARNINGS})

# A shading program's cost per shading point and per instruction (Google Benchmark;
# run by hand: bench/latest/shader_cost.md; not a test).
find_package(benchmark REQUIRED)
add_executable(strata_shader_cost shader_cost.cpp)
target_link_libraries(strata_shader_cost PRIVATE strata_engine benchmark::benchmark)
target_compile_options(strata_shader_cost PRIVATE ${STRATA_WARNINGS})
