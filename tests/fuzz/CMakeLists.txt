# Fuzz suite of the extension module (fuzz_bindings.py): malformed input for every
# binding entry point, each case in a forked child with a deadline. Cases that fail on
# main today are listed in known_failures.py and do not fail the test.
set(STRATA_FUZZ_ENVIRONMENT "STRATA_CORE_MODULE=$<TARGET_FILE:_core>")
if(STRATA_SANITIZE)
  # Python itself is not instrumented: the ASan runtime must be loaded before anything
  # else, and Python's deliberate leaks at exit are no finding. The suite allows a
  # longer deadline per case and skips the cases the plain build already runs for
  # nothing new: known failures, and those asking for tens of GB (which the
  # sanitizer's allocator cannot refuse with std::bad_alloc).
  # libstdc++ is preloaded with it so that ASan finds the C++ runtime it intercepts
  # (__cxa_throw): Python links no C++ library of its own.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE STRATA_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE STRATA_LIBSTDCXX OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND STRATA_FUZZ_ENVIRONMENT
       "LD_PRELOAD=${STRATA_LIBASAN}:${STRATA_LIBSTDCXX}"
       "ASAN_OPTIONS=detect_leaks=0"
       "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1"
       "STRATA_FUZZ_SANITIZED=1")
endif()
add_test(NAME fuzz_bindings COMMAND ${STRATA_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_bindings.py)
set_tests_properties(fuzz_bindings PROPERTIES
  ENVIRONMENT "${STRATA_FUZZ_ENVIRONMENT}"
  TIMEOUT 1200)
