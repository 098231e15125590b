# Every test runs through ctest: C++ unit tests, Python tests of the bindings, the
# bindings' fuzz suite, end-to-end tests inside `blender -b`.
add_subdirectory(cpp)
add_subdirectory(python)
add_subdirectory(fuzz)
add_subdirectory(blender)

# A profile-guided build (STRATA_PROFILE=use, as scripts/setup.sh builds) has counts
# for the kernel's sources.
if(STRATA_PROFILE STREQUAL "use")
  add_test(NAME build_profile_covers_the_kernel
    COMMAND ${CMAKE_COMMAND} -DPROFILE_DIR=${STRATA_PROFILE_DIR}
            "-DSOURCES=integrator/path_tracer.cpp;bsdf/bsdf.cpp;bsdf/lobes.cpp;light/light.cpp;light/light_sampler.cpp;scene/surface_point.cpp;render/session.cpp;film/film.cpp;camera/camera.cpp"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/build/check_profile.cmake)
endif()
