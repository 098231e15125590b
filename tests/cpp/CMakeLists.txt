# C++ unit tests of the core (GoogleTest), mirroring engine/src.
find_package(GTest REQUIRED)
file(GLOB_RECURSE STRATA_CPP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(strata_cpp_tests ${STRATA_CPP_TESTS} support/chi2.cpp support/lobe_checks.cpp support/test_scenes.cpp)
target_include_directories(strata_cpp_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_cpp_tests PRIVATE strata_engine GTest::gtest_main OpenImageIO OpenImageIO_Util)
target_compile_options(strata_cpp_tests PRIVATE ${STRATA_WARNINGS})
include(GoogleTest)
gtest_discover_tests(strata_cpp_tests TEST_PREFIX "cpp." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
