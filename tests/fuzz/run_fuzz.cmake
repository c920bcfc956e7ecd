# run_fuzz.cmake: the CTest driver of the fuzz tests (cmake -P).
#   MODE=fuzz:   fresh WORK dir, then FUZZER -seed=1 -runs=RUNS -max_total_time=TIME
#                -reload=0 -use_cmp=0 -timeout=10 -rss_limit_mb=2048
#                -max_len=MAX_LEN WORK/corpus CORPORA...
#                (CORPORA: '|'-separated seed dirs, read only; new inputs go to
#                WORK/corpus, crashes to WORK/artifacts/).
#   MODE=replay: FUZZER on every file matching the '|'-separated FILES_IN globs, each
#                run once (no fuzzing): the regression inputs and full-size seeds.
#   MODE=pending: FUZZER on the one file FILES_IN with OSDM_FUZZ_STRICT=1: a known,
#                reported bug (pending/README.md). Passes while it still violates
#                a harness invariant; fails once it no longer does (fixed: move the
#                file to regressions/ and drop the relaxation) or fails otherwise.
# Fails on a non-zero exit (crash, abort, leak, timeout, out of memory) and on any
# sanitizer report in the output, printing the output's tail and the artifacts.
foreach(v FUZZER WORK MODE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_fuzz.cmake: ${v} is not set")
  endif()
endforeach()
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
set(ENV{ASAN_OPTIONS} "detect_leaks=1:abort_on_error=0:allocator_may_return_null=0")
set(ENV{OMP_NUM_THREADS} "1")
if(MODE STREQUAL "pending")
  set(ENV{OSDM_FUZZ_STRICT} "1")
endif()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/corpus" "${WORK}/artifacts" "${WORK}/tmp")
set(ENV{TMPDIR} "${WORK}/tmp")
set(common -timeout=10 -rss_limit_mb=2048 -artifact_prefix=${WORK}/artifacts/)

if(MODE STREQUAL "fuzz")
  string(REPLACE "|" ";" corpora "${CORPORA}")
  set(dirs)
  foreach(d ${corpora})
    if(IS_DIRECTORY "${d}")
      list(APPEND dirs "${d}")
    endif()
  endforeach()
  # Deterministic, on any machine and in any environment: the fixed seed, no
  # re-reading of the corpus dir by the clock (-reload=0), and no comparison-guided
  # mutations (-use_cmp=0: they record pointer values, which move with the
  # environment's size); the stack-depth feature is compiled out (CMakeLists.txt).
  set(cmd "${FUZZER}" -seed=1 -runs=${RUNS} -max_total_time=${TIME} -max_len=${MAX_LEN} -reload=0 -use_cmp=0
      -print_final_stats=1 ${common} "${WORK}/corpus" ${dirs})
elseif(MODE STREQUAL "pending")
  set(cmd "${FUZZER}" ${common} "${FILES_IN}")
elseif(MODE STREQUAL "replay")
  string(REPLACE "|" ";" indirs "${FILES_IN}")
  set(files)
  foreach(d ${indirs})
    file(GLOB found LIST_DIRECTORIES false "${d}")
    list(SORT found)
    list(APPEND files ${found})
  endforeach()
  if(NOT files)
    message(STATUS "no inputs to replay in ${FILES_IN}")
    return()
  endif()
  list(LENGTH files nfiles)
  message(STATUS "replaying ${nfiles} inputs")
  set(cmd "${FUZZER}" ${common} ${files})
else()
  message(FATAL_ERROR "run_fuzz.cmake: unknown MODE ${MODE}")
endif()

string(TIMESTAMP t0 "%s")
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out WORKING_DIRECTORY "${WORK}")
string(TIMESTAMP t1 "%s")
math(EXPR secs "${t1} - ${t0}")
file(WRITE "${WORK}/output.txt" "${out}")
string(LENGTH "${out}" len)
set(tail "${out}")
if(len GREATER 6000)
  math(EXPR from "${len} - 6000")
  string(SUBSTRING "${out}" ${from} 6000 tail)
endif()
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" units "${out}")
string(REGEX MATCH "stat::average_exec_per_sec: *[0-9]+" last "${out}")
file(GLOB artifacts "${WORK}/artifacts/*")
if(MODE STREQUAL "pending")
  string(REGEX MATCH "fuzz invariant violated: [^\n]*" what "${out}")
  if(rc EQUAL 0)
    message(FATAL_ERROR "${FILES_IN} no longer fails: the bug is fixed. Move it to regressions/ and "
            "drop its relaxation in the harness (pending/README.md).")
  elseif(NOT what OR out MATCHES "(ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:)")
    message("${tail}")
    message(FATAL_ERROR "${FILES_IN} fails in another way than recorded (exit ${rc})")
  endif()
  message(STATUS "known bug, still present: ${what}")
  return()
endif()
if(NOT rc EQUAL 0 OR out MATCHES "(ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:|SUMMARY: [A-Za-z]+Sanitizer|fuzz invariant violated)")
  message("${tail}")
  message(FATAL_ERROR "fuzzer failed (exit ${rc}) after ${secs} s; full output in ${WORK}/output.txt; "
          "inputs: ${artifacts}\nAdd the input to tests/fuzz/regressions/<harness>/ once fixed.")
endif()
string(REGEX MATCH "#[0-9]+[ \t]+DONE[^\n]*" done "${out}")
message(STATUS "ok in ${secs} s: ${units} ${last}\n${done}")
