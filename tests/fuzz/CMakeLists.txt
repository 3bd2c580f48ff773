# libFuzzer targets for every parser and decoder of outside data (docs/reliability.md,
# "Fuzzing"): fuzz_TARGET from TARGET_fuzzer.cpp, its seeds in corpus/TARGET/, its dictionary
# dict/TARGET.dict, and a smoke run in ctest (label fuzz, GRASPCTL_FUZZ_SMOKE_SECONDS each).
set(GRASPCTL_FUZZ_SMOKE_SECONDS 30 CACHE STRING "Length of each fuzz target's smoke run in ctest [s]")

add_library(graspctl_fuzz_database STATIC fuzz_database.cpp)
target_include_directories(graspctl_fuzz_database PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(graspctl_fuzz_database PUBLIC graspctl::trials graspctl::storage
  PRIVATE graspctl_options)

# graspctl_fuzzer(TARGET DEPENDS targets...)
function(graspctl_fuzzer target)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  add_executable(fuzz_${target} ${target}_fuzzer.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ${ARG_DEPENDS} graspctl_options)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz_${target}
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run-fuzzer.sh" "$<TARGET_FILE:fuzz_${target}>" ${target}
      -max_total_time=${GRASPCTL_FUZZ_SMOKE_SECONDS})
  math(EXPR timeout "${GRASPCTL_FUZZ_SMOKE_SECONDS} + 120")
  set_tests_properties(fuzz_${target} PROPERTIES
    LABELS fuzz TIMEOUT ${timeout} ENVIRONMENT "${GRASPCTL_SANITIZER_ENV}")
endfunction()

graspctl_fuzzer(campaign DEPENDS graspctl::trials)
graspctl_fuzzer(objects DEPENDS graspctl::sim)
graspctl_fuzzer(hand_model DEPENDS graspctl::sim)
graspctl_fuzzer(can DEPENDS graspctl::drivers)
graspctl_fuzzer(query_filter DEPENDS graspctl::console graspctl_fuzz_database)
graspctl_fuzzer(sql_guard DEPENDS graspctl_fuzz_database SQLite::SQLite3)
