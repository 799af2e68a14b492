# libFuzzer targets (clang only; tests/CMakeLists.txt adds this folder when BOOMGOV_FUZZ is on).
# Adding a target is one line: boomgov_add_fuzz_target(NAME) for fuzz_NAME.cpp here, with its
# seed corpus in corpus/NAME/ (and extra libraries after NAME if it needs any). Each target also
# becomes the ctest test fuzz_NAME (label "fuzz"), a bounded run over the seeds: any crash,
# timeout, leak or sanitizer report fails it.

set(BOOMGOV_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz test runs")
set(BOOMGOV_FUZZ_TIMEOUT 10 CACHE STRING "Seconds one input may take before libFuzzer calls it a hang")

function(boomgov_add_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE boomgov::compiler boomgov::runtime boomgov_warnings ${ARGN})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
  # New inputs go to the first (build-tree) folder; the seeds in the source tree stay as they are.
  add_test(NAME fuzz_${name}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
            $<TARGET_FILE:fuzz_${name}> -max_total_time=${BOOMGOV_FUZZ_SECONDS} -timeout=${BOOMGOV_FUZZ_TIMEOUT}
            -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash_${name}-
            ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  file(MAKE_DIRECTORY ${work})
endfunction()

boomgov_add_fuzz_target(site_parser)
boomgov_add_fuzz_target(artifact_loader)
boomgov_add_fuzz_target(trajectory_csv boomgov::report)
