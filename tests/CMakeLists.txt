# tests: every tests/test_*.c is a cmocka program linked to core; every
# tests/test_*.cpp one linked to osd_manifold (test_om_*.cpp only with OpenMesh).
# Each is one CTest test.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
set(OSDM_SHARED_MESHES ${PROJECT_SOURCE_DIR}/../shared/meshes)
add_library(osdm_testlib STATIC testlib/test_meshes.c)
target_include_directories(osdm_testlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testlib ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(osdm_testlib PUBLIC osdm_core)
target_compile_definitions(osdm_testlib PUBLIC
  OSDM_SHARED_MESHES="${OSDM_SHARED_MESHES}"
  OSDM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  OSDM_BINARY_DIR="${PROJECT_BINARY_DIR}")

file(GLOB OSDM_C_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${OSDM_C_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE osdm_testlib osdm_core PkgConfig::CMOCKA)
  add_test(NAME ${name} COMMAND ${name})
endforeach()

file(GLOB OSDM_CXX_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${OSDM_CXX_TESTS})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^test_om_" AND NOT OSDM_WITH_OPENMESH)
    continue() # test_om_*: checks against OpenMesh, only in builds with it
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE osdm_testlib osd_manifold PkgConfig::CMOCKA)
  if(OSDM_WITH_OPENMESH)
    target_compile_definitions(${name} PRIVATE OSDM_HAVE_OPENMESH=1)
    target_link_libraries(${name} PRIVATE OpenMeshCore)
  endif()
  add_test(NAME ${name} COMMAND ${name})
endforeach()

# Command-line tests (exit codes, JSON) are shell scripts run against the built program.
file(GLOB OSDM_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
foreach(src ${OSDM_CLI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME ${name} COMMAND sh ${src} $<TARGET_FILE:osdm> ${OSDM_SHARED_MESHES} ${PROJECT_SOURCE_DIR})
endforeach()
# valgrind memcheck on `osdm demo --quick` (tests/valgrind_demo.sh): only without the
# sanitizers (valgrind and ASan do not mix) and where the demo is built; exit 77 (no
# valgrind installed) is reported as skipped.
if(NOT OSDM_SANITIZE AND TARGET osdm_compare)
  add_test(NAME valgrind_demo
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/valgrind_demo.sh $<TARGET_FILE:osdm> ${OSDM_SHARED_MESHES} ${PROJECT_SOURCE_DIR})
  set_tests_properties(valgrind_demo PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
# cli_report_chromium: the compare report in headless Chromium; exit 77 (no chromium
# installed) is reported as skipped; without the comparison harness it is disabled.
set_tests_properties(cli_report_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
if(NOT TARGET osdm_compare)
  set_tests_properties(cli_report_chromium PROPERTIES DISABLED TRUE)
endif()
if(OSDM_SANITIZE AND TEST cli_install)
  # The installed libraries are instrumented: the consumer must link the runtimes too.
  set_tests_properties(cli_install PROPERTIES ENVIRONMENT "OSDM_CONSUMER_FLAGS=-fsanitize=address,undefined")
endif()

# test_cmp_*: the comparison harness (compare/), linked to osdm_compare; in builds
# without it (no OpenSubdiv or Embree) they are not built and show as disabled.
foreach(src ${OSDM_CXX_TESTS})
  get_filename_component(name ${src} NAME_WE)
  if(NOT name MATCHES "^test_cmp_")
    continue()
  endif()
  if(TARGET osdm_compare)
    target_link_libraries(${name} PRIVATE osdm_compare)
  else()
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    set_tests_properties(${name} PROPERTIES DISABLED TRUE)
  endif()
endforeach()
add_subdirectory(fuzz) # libFuzzer harnesses; only with -DOSDM_FUZZ=ON (tests/fuzz/CMakeLists.txt)

if(OSDM_WITH_OPENSUBDIV)
  add_subdirectory(swap_example)
endif()
