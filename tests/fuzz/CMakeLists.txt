# tests/fuzz: libFuzzer harnesses (OSDM_FUZZ=ON, clang only) and their CTest tests.
#
# core (and meshFile.cpp for PLY/STL) is compiled a second time here, instrumented
# with -fsanitize=fuzzer-no-link,address,undefined and assertions on, so the rest
# of the build stays an ordinary one. Per harness H (obj, off, meshfile, topology,
# spline, spline_load: saved splines, whose seeds seedgen makes too) these tests,
# label "fuzz":
#   fuzz_H             fuzzes for a fixed number of runs, deterministic (run_fuzz.cmake),
#                      capped by -max_total_time, from the seed corpora;
#   fuzz_H_regressions runs the harness once on each file of regressions/H/ (and,
#                      for the parsers, on the full-size shared meshes);
#   fuzz_H_pending_F   one per reproducer F of a known bug in pending/H/ (reported,
#                      not fixed yet): passes while the bug is there (README.md there).
# fuzz_seeds (a fixture) writes the generated seeds first (seedgen.c).
if(NOT OSDM_FUZZ)
  return()
endif()
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "OSDM_FUZZ needs clang (libFuzzer): -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

set(OSDM_FUZZ_TIME_SCALE 1 CACHE STRING "Multiplies the runs and time cap of every fuzz test (longer local runs)")
set(fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1 -UNDEBUG)
# No stack-depth coverage: its feature depends on where the stack starts (the
# environment's size), which would make the fuzz tests' runs differ between shells.
set(fuzz_cov_flags -fno-sanitize-coverage=stack-depth)
set(fuzz_src ${CMAKE_CURRENT_SOURCE_DIR})
set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR})

# Instrumented core: the same sources and OpenMP as osdm_core (the harnesses ask for one thread).
get_target_property(core_sources osdm_core SOURCES)
set(fuzz_core_sources)
foreach(s ${core_sources})
  if(IS_ABSOLUTE "${s}")
    list(APPEND fuzz_core_sources "${s}")
  else()
    list(APPEND fuzz_core_sources "${PROJECT_SOURCE_DIR}/core/${s}")
  endif()
endforeach()
add_library(osdm_fuzz_core STATIC ${fuzz_core_sources})
target_include_directories(osdm_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_SOURCE_DIR}/core)
target_compile_options(osdm_fuzz_core PUBLIC ${fuzz_flags} PRIVATE -fsanitize=fuzzer-no-link ${fuzz_cov_flags})
target_link_libraries(osdm_fuzz_core PUBLIC CHOLMOD::CHOLMOD m)
# Comparison tracing (libFuzzer's guide to magic values, for runs by hand: the CTest
# runs pass -use_cmp=0) only where the input is read and checked: in the numerical
# files it more than halves the speed and finds nothing (it does not see
# floating-point comparisons).
foreach(s ${fuzz_core_sources})
  get_filename_component(n ${s} NAME_WE)
  if(NOT n MATCHES "^(io_.*|mesh|topology|error)$")
    set_source_files_properties(${s} PROPERTIES COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)
  endif()
endforeach()
if(OpenMP_C_FOUND)
  target_link_libraries(osdm_fuzz_core PUBLIC OpenMP::OpenMP_C)
endif()

function(osdm_fuzz_harness name)
  add_executable(fuzz_${name} ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${fuzz_src} ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${fuzz_cov_flags})
  target_link_libraries(fuzz_${name} PRIVATE osdm_fuzz_core)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

osdm_fuzz_harness(obj fuzz_obj.c)
osdm_fuzz_harness(off fuzz_off.c)
osdm_fuzz_harness(topology fuzz_topology.c)
set(fuzz_harnesses obj off topology)
if(OSDM_WITH_OPENMESH)
  osdm_fuzz_harness(meshfile fuzz_meshfile.cpp ${PROJECT_SOURCE_DIR}/osd_manifold/meshFile.cpp)
  target_compile_definitions(fuzz_meshfile PRIVATE OSDM_HAVE_OPENMESH=1)
  target_link_libraries(fuzz_meshfile PRIVATE OpenMeshCore)
  list(APPEND fuzz_harnesses meshfile)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/core/spline.c AND EXISTS ${PROJECT_SOURCE_DIR}/core/include/osdm/osdm_spline.h)
  osdm_fuzz_harness(spline fuzz_spline.c)
  list(APPEND fuzz_harnesses spline)
  if(EXISTS ${PROJECT_SOURCE_DIR}/core/spline_io.c)
    osdm_fuzz_harness(spline_load fuzz_spline_load.c)
    list(APPEND fuzz_harnesses spline_load)
  endif()
else()
  message(STATUS "fuzz: no core/spline.c yet, fuzz_spline not built")
endif()

# Generated seeds (not instrumented: an ordinary program over the ordinary library).
add_executable(osdm_fuzz_seedgen seedgen.c)
target_include_directories(osdm_fuzz_seedgen PRIVATE ${fuzz_src})
target_link_libraries(osdm_fuzz_seedgen PRIVATE osdm_testlib osdm_core)
set(shared_small ${OSDM_SHARED_MESHES}/decimated-knight.off ${OSDM_SHARED_MESHES}/bad/hourglass_ico.obj
                 ${OSDM_SHARED_MESHES}/bad/moebius.obj)
set(shared_found)
foreach(f ${shared_small})
  if(EXISTS ${f})
    list(APPEND shared_found ${f})
  endif()
endforeach()
add_test(NAME fuzz_seeds COMMAND osdm_fuzz_seedgen ${fuzz_bin}/seeds --saved ${PROJECT_SOURCE_DIR}/data/eight.off
                                  ${shared_found})
set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP osdm_fuzz_seeds LABELS fuzz)

# Per harness: runs, a time cap (seconds), the longest input and the seed dirs. The
# runs make a test deterministic (the same inputs every time, see run_fuzz.cmake);
# on 2 cores with two tests at a time they take 5-15 s each, a fraction of the cap,
# which only bounds the time on a slower or busier machine.
set(gen ${fuzz_bin}/seeds)
set(fuzz_obj_args 60000 25 4096 "${fuzz_src}/seeds/obj|${gen}/obj|${OSDM_SHARED_MESHES}|${OSDM_SHARED_MESHES}/bad")
set(fuzz_off_args 100000 25 4096 "${fuzz_src}/seeds/off|${gen}/off|${OSDM_SHARED_MESHES}")
set(fuzz_meshfile_args 30000 25 4096 "${fuzz_src}/seeds/meshfile|${gen}/meshfile")
set(fuzz_topology_args 60000 25 4096 "${gen}/arrays")
set(fuzz_spline_args 12000 40 4096 "${gen}/arrays")
# the saved splines of seedgen's small meshes are 15-60 KB
set(fuzz_spline_load_args 40000 20 131072 "${gen}/saved")
# Full-size inputs replayed once, no truncation.
set(fuzz_obj_replay "${OSDM_SHARED_MESHES}/*.obj|${OSDM_SHARED_MESHES}/bad/*.obj")
set(fuzz_off_replay "${OSDM_SHARED_MESHES}/*.off")
set(fuzz_spline_load_replay "${gen}/saved_large/*")

foreach(h ${fuzz_harnesses})
  list(GET fuzz_${h}_args 0 runs)
  list(GET fuzz_${h}_args 1 time)
  list(GET fuzz_${h}_args 2 maxlen)
  list(GET fuzz_${h}_args 3 corpora)
  math(EXPR runs "${runs} * ${OSDM_FUZZ_TIME_SCALE}")
  math(EXPR time "${time} * ${OSDM_FUZZ_TIME_SCALE}")
  add_test(NAME fuzz_${h}
           COMMAND ${CMAKE_COMMAND} -DMODE=fuzz -DFUZZER=$<TARGET_FILE:fuzz_${h}> -DWORK=${fuzz_bin}/work_${h}
                   -DRUNS=${runs} -DTIME=${time} -DMAX_LEN=${maxlen} "-DCORPORA=${corpora}"
                   -P ${fuzz_src}/run_fuzz.cmake)
  math(EXPR limit "${time} + 60")
  set_tests_properties(fuzz_${h} PROPERTIES FIXTURES_REQUIRED osdm_fuzz_seeds LABELS fuzz TIMEOUT ${limit})
  set(replay "${fuzz_src}/regressions/${h}/*")
  if(DEFINED fuzz_${h}_replay)
    set(replay "${replay}|${fuzz_${h}_replay}")
  endif()
  add_test(NAME fuzz_${h}_regressions
           COMMAND ${CMAKE_COMMAND} -DMODE=replay -DFUZZER=$<TARGET_FILE:fuzz_${h}>
                   -DWORK=${fuzz_bin}/work_${h}_regressions "-DFILES_IN=${replay}" -P ${fuzz_src}/run_fuzz.cmake)
  set_tests_properties(fuzz_${h}_regressions PROPERTIES LABELS fuzz TIMEOUT 120)
  if(h STREQUAL "spline_load")
    set_tests_properties(fuzz_${h}_regressions PROPERTIES FIXTURES_REQUIRED osdm_fuzz_seeds)
  endif()
  file(GLOB pending CONFIGURE_DEPENDS ${fuzz_src}/pending/${h}/*)
  foreach(f ${pending})
    get_filename_component(n ${f} NAME_WE)
    add_test(NAME fuzz_${h}_pending_${n}
             COMMAND ${CMAKE_COMMAND} -DMODE=pending -DFUZZER=$<TARGET_FILE:fuzz_${h}>
                     -DWORK=${fuzz_bin}/work_${h}_pending_${n} -DFILES_IN=${f} -P ${fuzz_src}/run_fuzz.cmake)
    set_tests_properties(fuzz_${h}_pending_${n} PROPERTIES LABELS fuzz TIMEOUT 120)
  endforeach()
endforeach()
