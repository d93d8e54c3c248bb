# libFuzzer targets (tests/fuzz/README.md). Built when ACUMEN_BUILD_FUZZ is on, which needs
# clang: the `debug` preset turns it on and compiles the whole project with ASan + UBSan and
# -fsanitize=fuzzer-no-link (coverage for the fuzzer), see the top-level CMakeLists.txt.
# One CTest test per target: libFuzzer first runs every stored input (corpus/, crashes/ and
# the seeds; a crash or sanitizer report in any fails the test), then fuzzes into a scratch
# corpus in the build folder until ACUMEN_FUZZ_SECONDS have passed in all (the stored-input
# pass always completes, even when it takes longer). One pass over the stored inputs, not two:
# under ASan it is most of the cost.
# 20 s each: about a minute in all, as issue 17 asks (it was 30 s, 1.5 min in all).
set(ACUMEN_FUZZ_SECONDS 20 CACHE STRING "seconds per fuzz target in CTest, stored inputs included")
set(ACUMEN_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# The models of the project are seeds of the two model targets (read only; new inputs go to
# the scratch corpus). Not tests/data/sym: its expansion-budget case takes 5 s even in a
# release build (reported), beyond the 10 s fuzz timeout under ASan.
set(ACUMEN_MODEL_SEEDS ${PROJECT_SOURCE_DIR}/examples ${PROJECT_SOURCE_DIR}/tests/data/lex
    ${PROJECT_SOURCE_DIR}/tests/data/parse ${PROJECT_SOURCE_DIR}/tests/data/resolve
    ${PROJECT_SOURCE_DIR}/tests/data/run
    ${PROJECT_SOURCE_DIR}/tests/data/golden/models)
foreach(target frontend pipeline scene)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  acumen_set_warnings(fuzz_${target})
  target_link_libraries(fuzz_${target} PRIVATE acumen::core)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set(stored ${ACUMEN_FUZZ_DIR}/corpus/${target} ${ACUMEN_FUZZ_DIR}/crashes/${target})
  if(NOT target STREQUAL "scene")
    list(APPEND stored ${ACUMEN_MODEL_SEEDS})
  endif()
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch/${target})
  file(MAKE_DIRECTORY ${scratch} ${scratch}-artifacts)
  add_test(NAME fuzz_${target}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   $<TARGET_FILE:fuzz_${target}> -max_total_time=${ACUMEN_FUZZ_SECONDS}
                   -rss_limit_mb=2048 -timeout=30 -max_len=16384 -print_final_stats=1
                   -artifact_prefix=${scratch}-artifacts/ ${scratch} ${stored})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
