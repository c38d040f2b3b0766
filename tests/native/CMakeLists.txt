# C++ tests: one file per core source file, shared tolerance helpers in testing.hpp.
find_package(GTest REQUIRED)
file(GLOB ROTKIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rotkit_tests ${ROTKIT_TEST_SOURCES})
target_link_libraries(rotkit_tests PRIVATE rotkit_core GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(rotkit_tests DISCOVERY_TIMEOUT 60)
# test_mass_kernel.cpp calls the per-instruction-set kernels of src/geometry directly.
target_include_directories(rotkit_tests PRIVATE ${PROJECT_SOURCE_DIR}/native/src)
# The mass-properties tests again with the kernels capped at SSE2 (ROTKIT_MASS_ISA, read by
# mass_kernel_dispatch.cpp), so the whole sweep runs on the baseline path too on a wider CPU.
gtest_discover_tests(rotkit_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "isa_sse2/"
                     TEST_FILTER "MassProperties.*:MassKernelDispatch.*:FusedKernel.*"
                     PROPERTIES ENVIRONMENT "ROTKIT_MASS_ISA=sse2")
