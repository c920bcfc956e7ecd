# tools: the osdm command-line program.
file(GLOB OSDM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/osdm*.c)
add_executable(osdm ${OSDM_TOOL_SOURCES})
target_include_directories(osdm PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(osdm PRIVATE osd_manifold osdm_core PkgConfig::CJSON)
set_target_properties(osdm PROPERTIES LINKER_LANGUAGE CXX)
# compare / bench / render / demo: the harness when it is built (OpenSubdiv + Embree),
# otherwise those commands say "not supported in this build".
if(TARGET osdm_compare)
  target_link_libraries(osdm PRIVATE osdm_compare)
  target_compile_definitions(osdm PRIVATE OSDM_HAVE_COMPARE=1)
endif()
# `osdm demo` finds the bundled mesh here when neither $OSDM_DATA_DIR nor ./data has it.
target_compile_definitions(osdm PRIVATE OSDM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(TARGETS osdm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
