# libFuzzer targets for every parser and decoder of outside data (docs/reliability.md,
# "Fuzzing"): fuzz_TARGET from TARGET_fuzzer.cpp, its seeds in corpus/TARGET/, its dictionary
# dict/TARGET.dict, and a smoke run in ctest (label fuzz, GRASPCTL_FUZZ_SMOKE_SECONDS each).
set(GRASPCTL_FUZZ_SMOKE_SECONDS 30 CACHE STRING "Length of each fuzz target's smoke run in ctest [s]")

# libFuzzer's coverage only where the targets' parsers and decoders are (the TOML readers with
# toml++ inlined into them, the CAN protocol and both ends of the link, the query filters and
# the SQL guard): the rest of the build, which the unit and integration tests run, stays without
# it. The libraries are the same ones the tests link; these files only carry the callbacks, which
# the sanitizer run-time answers where libFuzzer is not linked.
set(fuzz_coverage_sources
  controller hand_model.cpp text_file.cpp toml_names.cpp controller_params.cpp
  protocol object_catalogue.cpp trial_parameters.cpp
  sim trial_parameters.cpp
  drivers can_protocol.cpp can_hand_backend.cpp hand_emulator.cpp virtual_bus.cpp
  storage database.cpp trial_store.cpp
  trials campaign.cpp
  console param_filters.cpp
  console/tui filter.cpp)
set(folder "")
foreach(item IN LISTS fuzz_coverage_sources)
  if(NOT item MATCHES "[.]cpp$")
    set(folder "${item}")
    continue()
  endif()
  set_source_files_properties("${PROJECT_SOURCE_DIR}/${folder}/${item}"
    DIRECTORY "${PROJECT_SOURCE_DIR}/${folder}"
    PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endforeach()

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
graspctl_fuzzer(can DEPENDS graspctl::drivers graspctl::protocol)
graspctl_fuzzer(query_filter DEPENDS graspctl::console graspctl_fuzz_database)
graspctl_fuzzer(sql_guard DEPENDS graspctl_fuzz_database SQLite::SQLite3)
