# Compiler flags shared by every graspctl target, and the helpers that declare libraries and tests.

add_library(graspctl_options INTERFACE)
target_compile_options(graspctl_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
# GCC 12's -Wrestrict reports overlaps inside libstdc++'s own string code at -O2 and above
# (GCC bugs 105329 and 105651): false positives in code that is not ours
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(graspctl_options INTERFACE -Wno-restrict)
endif()
if(GRASPCTL_WERROR)
  target_compile_options(graspctl_options INTERFACE -Werror)
endif()

# graspctl_library(NAME SOURCES... DEPENDS targets...): the library of one top-level folder, with
# the alias graspctl::NAME; its headers are included as "NAME/header.hpp".
function(graspctl_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  if(NOT ARG_SOURCES)
    # a folder whose parts have not landed yet: headers only, same name and dependencies
    add_library(graspctl_${name} INTERFACE)
    target_include_directories(graspctl_${name} INTERFACE "${PROJECT_SOURCE_DIR}")
    target_link_libraries(graspctl_${name} INTERFACE ${ARG_DEPENDS})
    add_library(graspctl::${name} ALIAS graspctl_${name})
    return()
  endif()
  add_library(graspctl_${name} STATIC ${ARG_SOURCES})
  target_include_directories(graspctl_${name} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(graspctl_${name} PUBLIC ${ARG_DEPENDS}
    PRIVATE graspctl_options ${ARG_PRIVATE_DEPENDS})
  add_library(graspctl::${name} ALIAS graspctl_${name})
endfunction()

# The tests' own code (the test programs and their support libraries, through
# graspctl_test_options) is compiled at GRASPCTL_TEST_OPTIMIZE, -O1 by default, after the build
# type's level: what the tests exercise, the libraries and the graspctl executable, keeps the
# build type's -O3; the tests' own code is not what they measure, and at -O3 it took almost half
# of a Release build's compile time (docs/reliability.md, CI's time).
set(GRASPCTL_TEST_OPTIMIZE "-O1" CACHE STRING
  "Optimisation level of the tests' own code (empty: the build type's)")
add_library(graspctl_test_options INTERFACE)
target_link_libraries(graspctl_test_options INTERFACE graspctl_options)
if(GRASPCTL_TEST_OPTIMIZE)
  target_compile_options(graspctl_test_options INTERFACE ${GRASPCTL_TEST_OPTIMIZE})
endif()
# GRASPCTL_TEST_PCH: the headers that almost every test includes (GoogleTest, Eigen,
# nlohmann/json) precompiled once, by graspctl_test_pch (tests/CMakeLists.txt), and reused by
# every test program. Off, each test compiles them itself: the check that every test includes
# what it uses.
option(GRASPCTL_TEST_PCH "Precompile the tests' common headers once" ON)

# graspctl_test(NAME SOURCES... DEPENDS targets... [LABELS labels...] [LONG patterns...]): one
# GoogleTest program, registered with ctest test by test. The tests that match a LONG pattern
# (gtest filter patterns: long physics campaigns) are labelled long-LABEL instead (one label:
# gtest_discover_tests cannot carry a list), so that -L LABEL still selects them and -LE long
# leaves them out, as the sanitizer pass of scripts/run-tests does (docs/reliability.md).
function(graspctl_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPENDS;LABELS;LONG" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} graspctl_test_options GTest::gtest
    GTest::gtest_main GTest::gmock)
  if(GRASPCTL_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM graspctl_test_pch)
  endif()
  target_compile_definitions(${name} PRIVATE
    GRASPCTL_DATA_DIR="${GRASPCTL_DATA_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # (a sanitizer build's run-time options come from the environment: gtest_discover_tests would
  # split a list-valued ENVIRONMENT property; see cmake/GraspctlSanitizers.cmake)
  if(NOT ARG_LONG)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
      PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
    return()
  endif()
  list(JOIN ARG_LONG ":" long)
  list(JOIN ARG_LABELS "-" labels)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${long}"
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${long}"
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "long-${labels}")
endfunction()

# graspctl_link_closure(OUT targets...): every library the targets reach through their link
# libraries (a static library's private ones included, since a program links them), as configured
# (alias targets resolved, $<LINK_ONLY:...> unwrapped; imported targets and plain libraries by
# name).
function(graspctl_link_closure out)
  set(seen "")
  set(todo ${ARGN})
  while(todo)
    list(POP_FRONT todo item)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    if(TARGET "${item}")
      get_target_property(aliased "${item}" ALIASED_TARGET)
      if(aliased)
        set(item "${aliased}")
      endif()
    endif()
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${item}")
    if(NOT TARGET "${item}")
      continue()
    endif()
    get_target_property(type "${item}" TYPE)
    set(properties INTERFACE_LINK_LIBRARIES)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      list(APPEND properties LINK_LIBRARIES)
    endif()
    foreach(property IN LISTS properties)
      get_target_property(libraries "${item}" ${property})
      if(libraries)
        list(APPEND todo ${libraries})
      endif()
    endforeach()
  endwhile()
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()
