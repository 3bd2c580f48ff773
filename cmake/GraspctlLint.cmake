# Targets that check the sources against .clang-format and .clang-tidy:
#   cmake --build build --target format-check   (fails on any difference)
#   cmake --build build --target format         (rewrites the files in place)
#   cmake --build build --target tidy           (clang-tidy on every source: scripts/run-tidy --all)
#   cmake --build build --target tidy-changed   (only what changed: scripts/run-tidy --changed)
file(GLOB_RECURSE GRASPCTL_LINT_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/controller/*.[ch]pp ${PROJECT_SOURCE_DIR}/quality/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/protocol/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/sim/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/drivers/*.[ch]pp ${PROJECT_SOURCE_DIR}/storage/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/trials/*.[ch]pp ${PROJECT_SOURCE_DIR}/console/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/render/*.[ch]pp ${PROJECT_SOURCE_DIR}/cluster/*.[ch]pp
  ${PROJECT_SOURCE_DIR}/tests/*.[ch]pp ${PROJECT_SOURCE_DIR}/benchmarks/*.[ch]pp)
find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
find_program(CLANG_TIDY NAMES clang-tidy clang-tidy-14)
if(CLANG_FORMAT)
  add_custom_target(format-check
    COMMAND ${CLANG_FORMAT} --dry-run --Werror ${GRASPCTL_LINT_SOURCES}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} COMMENT "Checking the sources against .clang-format")
  add_custom_target(format
    COMMAND ${CLANG_FORMAT} -i ${GRASPCTL_LINT_SOURCES}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} COMMENT "Formatting the sources")
endif()
if(CLANG_TIDY)
  add_custom_target(tidy
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/run-tidy ${CMAKE_BINARY_DIR} --all
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} COMMENT "Running clang-tidy on every source" USES_TERMINAL)
  add_custom_target(tidy-changed
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/run-tidy ${CMAKE_BINARY_DIR} --changed
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} COMMENT "Running clang-tidy on the changed sources"
    USES_TERMINAL)
endif()
