# C++ tests: one file per core source file, shared tolerance helpers in testing.hpp.
find_package(GTest REQUIRED)
file(GLOB ROTKIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rotkit_tests ${ROTKIT_TEST_SOURCES})
target_link_libraries(rotkit_tests PRIVATE rotkit_core GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(rotkit_tests DISCOVERY_TIMEOUT 60)
# test_mass_kernel.cpp calls the per-instruction-set kernels of src/geometry directly.
target_include_directories(rotkit_tests PRIVATE ${PROJECT_SOURCE_DIR}/native/src)
