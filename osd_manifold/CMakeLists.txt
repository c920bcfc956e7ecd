# osd_manifold: the C++17 layer over core: OpenSubdiv-shaped Far / Osd / Bfr / Sdc
# classes (subdirectories named as OpenSubdiv's), OpenMesh adapters, mesh files.
file(GLOB OSDM_CXX_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/far/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/osd/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bfr/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sdc/*.cpp)
add_library(osd_manifold ${OSDM_CXX_SOURCES})
add_library(OsdManifold::osd_manifold ALIAS osd_manifold)
set_target_properties(osd_manifold PROPERTIES EXPORT_NAME osd_manifold)

# osd_manifold/config.h: what this build has (OpenSubdiv re-exports in bfr/).
if(OSDM_WITH_OPENSUBDIV)
  set(OSDM_HAVE_OPENSUBDIV_VALUE 1)
else()
  set(OSDM_HAVE_OPENSUBDIV_VALUE 0)
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/config.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/osd_manifold/config.h @ONLY)

target_include_directories(osd_manifold
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(osd_manifold PUBLIC osdm_core)
if(OSDM_WITH_OPENMESH)
  target_compile_definitions(osd_manifold PRIVATE OSDM_HAVE_OPENMESH=1)
  target_link_libraries(osd_manifold PUBLIC OpenMeshCore)
endif()
if(OSDM_WITH_OPENSUBDIV)
  # Bfr::Tessellation / Parameterization are OpenSubdiv's own. The installed
  # package names the library file, since it does not look for OpenSubdiv itself.
  target_link_libraries(osd_manifold PUBLIC
    $<BUILD_INTERFACE:OpenSubdiv::osdCPU> $<INSTALL_INTERFACE:${OPENSUBDIV_CPU_LIBRARY}>)
endif()
if(OpenMP_CXX_FOUND)
  # OmpEvaluator. Consumers of the installed package get the OpenMP runtime through core.
  target_link_libraries(osd_manifold PRIVATE $<BUILD_INTERFACE:OpenMP::OpenMP_CXX>)
endif()

install(TARGETS osd_manifold EXPORT OsdManifoldTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Headers under include/osd_manifold/, mirroring OpenSubdiv's paths (far/, osd/, bfr/, sdc/).
if(OSDM_WITH_OPENSUBDIV)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/osd_manifold
          FILES_MATCHING PATTERN "*.h")
else()
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/osd_manifold
          FILES_MATCHING PATTERN "*.h" PATTERN "tessellation.h" EXCLUDE)
endif()
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/osd_manifold/config.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/osd_manifold)
