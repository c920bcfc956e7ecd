# core: the C11 library (all the mathematics); one concern per source file.
file(GLOB OSDM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(osdm_core ${OSDM_CORE_SOURCES})
add_library(OsdManifold::core ALIAS osdm_core)
set_target_properties(osdm_core PROPERTIES EXPORT_NAME core OUTPUT_NAME osdm)
target_include_directories(osdm_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(osdm_core PRIVATE CHOLMOD::CHOLMOD PUBLIC m)
if(OpenMP_C_FOUND)
  target_link_libraries(osdm_core PUBLIC OpenMP::OpenMP_C)
endif()
install(TARGETS osdm_core EXPORT OsdManifoldTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/osdm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
