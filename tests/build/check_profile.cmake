# ctest build_profile_covers_the_kernel (a build with STRATA_PROFILE=use): the training
# renders wrote counts for the kernel's sources under the names this build's compiler
# looks them up by (-fprofile-prefix-path: the object path relative to the build tree,
# '/' as '#'), and the kernel's functions ran (gcov-dump lists a non-zero arc count).
# Without them the build would be silently unoptimised: GCC compiles a source
# without counts as without profile.
#   cmake -DPROFILE_DIR=<dir> -DSOURCES=<a;b;...> -P check_profile.cmake
foreach(source IN LISTS SOURCES)
  string(REPLACE "/" "#" name "engine/CMakeFiles/strata_engine.dir/src/${source}.gcda")
  set(gcda "${PROFILE_DIR}/${name}")
  if(NOT EXISTS "${gcda}")
    message(FATAL_ERROR "no training counts for engine/src/${source}: ${gcda} is missing")
  endif()
  execute_process(COMMAND gcov-dump -l "${gcda}" OUTPUT_VARIABLE dump RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR "gcov-dump could not read ${gcda}")
  endif()
  # A function's arc counters print "(all zero)" after "counts" unless it ran.
  string(REGEX MATCHALL "COUNTERS arcs [0-9]+ counts\n" ran "${dump}")
  list(LENGTH ran functions_run)
  if(functions_run EQUAL 0)
    message(FATAL_ERROR "the training never ran engine/src/${source}: every count in ${gcda} is zero")
  endif()
  message(STATUS "${source}: ${functions_run} functions ran in training")
endforeach()
