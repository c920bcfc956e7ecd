# tools: the osdm command-line program.
file(GLOB OSDM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/osdm*.c)
add_executable(osdm ${OSDM_TOOL_SOURCES})
target_include_directories(osdm PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(osdm PRIVATE osd_manifold osdm_core PkgConfig::CJSON)
set_target_properties(osdm PROPERTIES LINKER_LANGUAGE CXX)
install(TARGETS osdm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
