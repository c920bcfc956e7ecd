# osd_manifold: the C++17 layer over core (OpenSubdiv-shaped API, OpenMesh adapters, mesh files).
file(GLOB OSDM_CXX_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(osd_manifold ${OSDM_CXX_SOURCES})
add_library(OsdManifold::osd_manifold ALIAS osd_manifold)
set_target_properties(osd_manifold PROPERTIES EXPORT_NAME osd_manifold)
target_include_directories(osd_manifold
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(osd_manifold PUBLIC osdm_core)
if(OSDM_WITH_OPENMESH)
  target_compile_definitions(osd_manifold PRIVATE OSDM_HAVE_OPENMESH=1)
  target_link_libraries(osd_manifold PUBLIC OpenMeshCore)
endif()
install(TARGETS osd_manifold EXPORT OsdManifoldTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/osd_manifold
        FILES_MATCHING PATTERN "*.h")
