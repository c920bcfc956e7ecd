# osd_manifold: manifold splines behind OpenSubdiv's interfaces.
cmake_minimum_required(VERSION 3.16)
project(osd_manifold VERSION 0.1.0 LANGUAGES C CXX)

option(OSDM_WITH_OPENSUBDIV "Build the parts that need OpenSubdiv" ON)
option(OSDM_WITH_EMBREE "Build the parts that need Embree" ON)
option(OSDM_WITH_OPENMESH "Build the parts that need OpenMesh (PLY/STL input)" ON)
option(OSDM_WERROR "Treat warnings as errors" OFF)
option(OSDM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OSDM_BUILD_TESTS "Build the tests" ON)
option(OSDM_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

add_compile_options(-Wall -Wextra)
if(OSDM_WERROR)
  add_compile_options(-Werror)
endif()
if(OSDM_SANITIZE)
  # vptr: OpenSubdiv's own downcast in GetLocalPointStencilTable() trips it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

include(GNUInstallDirs)
find_package(CHOLMOD REQUIRED)
find_package(OpenMP COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

if(OSDM_WITH_OPENSUBDIV)
  find_package(OpenSubdivCPU REQUIRED)
endif()
if(OSDM_WITH_EMBREE)
  find_package(embree 3 CONFIG REQUIRED)
endif()
if(OSDM_WITH_OPENMESH)
  find_package(OpenMesh CONFIG REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(osd_manifold)
add_subdirectory(compare)
add_subdirectory(tools)

if(OSDM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installed CMake package: find_package(OsdManifold CONFIG)
include(CMakePackageConfigHelpers)
install(EXPORT OsdManifoldTargets NAMESPACE OsdManifold::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/OsdManifold)
configure_package_config_file(cmake/OsdManifoldConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/OsdManifoldConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/OsdManifold)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/OsdManifoldConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/OsdManifoldConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/OsdManifoldConfigVersion.cmake
              cmake/FindCHOLMOD.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/OsdManifold)
