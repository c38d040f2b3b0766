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
