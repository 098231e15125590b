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

add_subdirectory(engine)
add_subdirectory(bindings)
add_subdirectory(addon)

if(STRATA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRATA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
