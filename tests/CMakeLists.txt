# Every test runs through ctest: C++ unit tests, Python tests of the bindings,
# end-to-end tests inside `blender -b`.
add_subdirectory(cpp)
add_subdirectory(python)
add_subdirectory(blender)
