# Dependencies come from Debian's packages (scripts/setup installs them).
find_package(glm REQUIRED CONFIG)
# Debian's OpenSubdivTargets.cmake names a static archive it does not ship, so
# find the shared library directly.
find_path(OSD_INCLUDE_DIR opensubdiv/version.h REQUIRED)
find_library(OSD_CPU_LIBRARY NAMES osdCPU REQUIRED)

file(GLOB_RECURSE ROTKIT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(rotkit_core STATIC ${ROTKIT_CORE_SOURCES})
target_include_directories(rotkit_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(rotkit_core PRIVATE ${OSD_INCLUDE_DIR})
target_link_libraries(rotkit_core PUBLIC glm::glm PRIVATE ${OSD_CPU_LIBRARY})
target_compile_definitions(rotkit_core PUBLIC GLM_FORCE_CTOR_INIT)
target_compile_options(rotkit_core PRIVATE -Wall -Wextra)
# The mass kernel per instruction set; src/geometry/mass_kernel_dispatch.cpp
# picks one at run time, so only these files are built for instructions beyond
# the x86-64 baseline.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/geometry/mass_kernel_avx2.cpp
                              PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  # fast_trig_many's AVX2 lanes: no -mfma, so that each product rounds as in the scalar code.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/math/fast_trig_many_avx2.cpp
                              PROPERTIES COMPILE_OPTIONS "-mavx2")
  set(ROTKIT_AVX512_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-mfma")
  # zig's clang (the manylinux_2_28 wheels, scripts/toolchain) keeps the 512-bit
  # registers as a feature of their own; GCC 12 does not know the flag.
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-mevex512 ROTKIT_CXX_HAS_MEVEX512)
  if(ROTKIT_CXX_HAS_MEVEX512)
    list(APPEND ROTKIT_AVX512_OPTIONS -mevex512)
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND ROTKIT_AVX512_OPTIONS -Wno-maybe-uninitialized)  # GCC 12 warns inside its own avx512fintrin.h
  endif()
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/geometry/mass_kernel_avx512.cpp
                              PROPERTIES COMPILE_OPTIONS "${ROTKIT_AVX512_OPTIONS}")
endif()

if(ROTKIT_BUILD_PYTHON)
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB ROTKIT_BINDING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp)
  pybind11_add_module(_native ${ROTKIT_BINDING_SOURCES})
  target_link_libraries(_native PRIVATE rotkit_core)
  if(SKBUILD)
    install(TARGETS _native LIBRARY DESTINATION rotkit)
  endif()
endif()
