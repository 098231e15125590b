# The core: knows nothing of Python or Blender.
file(GLOB_RECURSE STRATA_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(strata_engine STATIC ${STRATA_ENGINE_SOURCES})
target_include_directories(strata_engine
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(strata_engine PUBLIC embree TBB::tbb PRIVATE OpenImageIO OpenImageIO_Util OpenColorIO)
# By library name: Debian's imported targets list include paths that do not exist
# (OpenImageIO: /usr/include/opencv4, OpenColorIO: /include) and CMake rejects them.
target_compile_options(strata_engine PRIVATE ${STRATA_WARNINGS})
# Kernel code: fast math is not used (NaN checks and robust offsets rely on IEEE).
# errno is never read, though: without -fmath-errno a sqrt is one instruction, not a
# compare and a branch to libm for negative inputs, and may be vectorised (the same
# results bit for bit).
target_compile_options(strata_engine PRIVATE -O3 -fno-math-errno)
# Profile-guided optimisation (the top-level CMakeLists.txt); what links the
# instrumented library links its counters' runtime too.
target_compile_options(strata_engine PRIVATE ${STRATA_PROFILE_COMPILE_OPTIONS})
target_link_options(strata_engine INTERFACE ${STRATA_PROFILE_LINK_OPTIONS})
# Hidden symbols: the extension exports only its module init, so calls between the
# core's files are direct (not through the PLT, as for interposable symbols) and
# Blender's loader resolves no core symbols at start-up. Link-time optimisation then
# inlines across the core's files (lobes into the BSDF mixture, Fresnel, normal
# decoding): normalmap.blend 0.97 of the time without (one thread, best of 5 runs in
# turn), the Cornell box the same.
set_target_properties(strata_engine PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  INTERPROCEDURAL_OPTIMIZATION ON)
