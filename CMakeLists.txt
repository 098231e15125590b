# Strata: the engine core library, the Python extension strata._core, the add-on
# package (with the extension inside), tests and benchmarks.
cmake_minimum_required(VERSION 3.20)
project(Strata VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STRATA_BUILD_TESTS "Build the tests" ON)
option(STRATA_BUILD_BENCH "Build the benchmarks" ON)

# The extension is loaded by Blender, which embeds Debian's system Python 3.11:
# build for that interpreter, never for whatever python3 comes first on PATH.
set(STRATA_PYTHON "/usr/bin/python3.11" CACHE FILEPATH "Python that Blender embeds")
set(Python_EXECUTABLE "${STRATA_PYTHON}" CACHE FILEPATH "" FORCE)
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.11 EXACT REQUIRED COMPONENTS Interpreter Development.Module)

find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian installs its package file straight into /usr/share/cmake.
find_package(OpenColorIO CONFIG REQUIRED HINTS /usr/share/cmake)
find_package(TBB REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# Warnings as errors on project code only (dependencies' headers are SYSTEM).
set(STRATA_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wno-missing-field-initializers)

# Profile-guided optimisation, in two builds (scripts/setup.sh runs both): "generate"
# builds an instrumented add-on whose training renders (scripts/profile_training.py)
# write branch and call counts into STRATA_PROFILE_DIR; "use" compiles with those
# counts, so GCC lays out, inlines and unrolls the kernel by measured frequencies. The
# arithmetic is untouched (no reassociation): the same images bit for bit. Object
# names in the counts are relative to each build tree, so the two trees may differ.
set(STRATA_PROFILE "" CACHE STRING "Profile-guided optimisation step: generate, use, or empty (off)")
set(STRATA_PROFILE_DIR "${CMAKE_BINARY_DIR}/profile-data" CACHE PATH "The training renders' counts")
# Options for the core library (engine/CMakeLists.txt); the tests and the bindings are
# compiled as without.
set(STRATA_PROFILE_COMPILE_OPTIONS)
set(STRATA_PROFILE_LINK_OPTIONS)
if(STRATA_PROFILE STREQUAL "generate")
  # Atomic counters: the training renders run on every core.
  set(STRATA_PROFILE_COMPILE_OPTIONS -fprofile-generate=${STRATA_PROFILE_DIR} -fprofile-update=atomic
                                     -fprofile-prefix-path=${CMAKE_BINARY_DIR})
  set(STRATA_PROFILE_LINK_OPTIONS -fprofile-generate=${STRATA_PROFILE_DIR})
elseif(STRATA_PROFILE STREQUAL "use")
  # Code the training never ran (a feature no training scene has) is compiled as
  # without a profile, not shrunk as cold; counts of since-edited functions are
  # skipped. The counts vary a little between trainings (threads), and with them
  # inlining: the flow-dependent warnings, prone to false alarms in inlined library
  # code, stay warnings so that no training can fail the build.
  set(STRATA_PROFILE_COMPILE_OPTIONS -fprofile-use=${STRATA_PROFILE_DIR} -fprofile-partial-training
                                     -fprofile-prefix-path=${CMAKE_BINARY_DIR} -Wno-missing-profile
                                     -Wno-coverage-mismatch -Wno-error=restrict -Wno-error=stringop-overflow
                                     -Wno-error=stringop-overread -Wno-error=array-bounds
                                     -Wno-error=maybe-uninitialized -Wno-error=free-nonheap-object)
elseif(NOT STRATA_PROFILE STREQUAL "")
  message(FATAL_ERROR "STRATA_PROFILE is generate, use or empty, not '${STRATA_PROFILE}'")
endif()

# AddressSanitizer and UndefinedBehaviorSanitizer on every project target, for CI's
# sanitizer build (scripts/run_tests.sh). Undefined behaviour stops the program like a
# memory error does, so no report scrolls past unnoticed. Python must load the ASan
# runtime first: tests/fuzz/CMakeLists.txt preloads it for the fuzz suite. The checks'
# code changes inlining, and GCC's flow-dependent warnings then see false overflows in
# library code: they stay warnings here (the plain build keeps them errors).
option(STRATA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(STRATA_SANITIZE)
  if(NOT STRATA_PROFILE STREQUAL "")
    message(FATAL_ERROR "STRATA_SANITIZE and STRATA_PROFILE are separate builds")
  endif()
  set(STRATA_SANITIZE_OPTIONS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(${STRATA_SANITIZE_OPTIONS} -g -Wno-error=restrict -Wno-error=stringop-overflow
                      -Wno-error=stringop-overread -Wno-error=array-bounds -Wno-error=maybe-uninitialized
                      -Wno-error=free-nonheap-object -Wno-error=null-dereference)
  add_link_options(${STRATA_SANITIZE_OPTIONS})
endif()

add_subdirectory(engine)
add_subdirectory(bindings)
add_subdirectory(addon)
if(STRATA_SANITIZE)
  # Link-time optimisation would compile the instrumented core again for each program
  # linking it (the C++ tests, the extension): the sanitizer build skips it.
  set_target_properties(strata_engine _core PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
endif()

if(STRATA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRATA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
