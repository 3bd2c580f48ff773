# The sanitizer and fuzzer builds (docs/reliability.md).
#
# GRASPCTL_SANITIZE: every target of the project (libraries, the graspctl executable, the tests)
# is compiled and linked with AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer,
# and any finding ends the program (-fno-sanitize-recover=all). It is built at
# GRASPCTL_SANITIZE_OPTIMIZE (-O1 by default, as the sanitizers' documentation advises) with
# line tables only. The tests run with the options in
# GRASPCTL_SANITIZER_ENV: halt_on_error=1 and the leak suppressions of
# tests/sanitizers/lsan.supp (only what ncurses, OSMesa and ODE keep until exit). They are written
# to BUILD_DIR/sanitizer-environment.sh, which the build (gtest discovery runs the test programs)
# and ctest need in their environment: source it first, as scripts/run-tests does. The fuzz
# targets' smoke tests also carry them as a test property.
#
# GRASPCTL_BUILD_FUZZERS: the libFuzzer targets of tests/fuzz (clang only). Implies
# GRASPCTL_SANITIZE; each fuzz target links -fsanitize=fuzzer, and only the sources of the
# parsers and decoders it drives are instrumented for libFuzzer's coverage
# (-fsanitize=fuzzer-no-link, tests/fuzz/CMakeLists.txt), so that the unit and integration tests
# of the same build do not pay for coverage in the controller's and the simulation's hot code.

if(GRASPCTL_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR
      "GRASPCTL_BUILD_FUZZERS needs clang's libFuzzer, but the C++ compiler is "
      "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}: configure a build directory of its own with "
      "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 (Debian 12: apt-get install "
      "clang-14 libclang-rt-14-dev)")
  endif()
  if(NOT GRASPCTL_BUILD_TESTS)
    message(FATAL_ERROR "GRASPCTL_BUILD_FUZZERS needs GRASPCTL_BUILD_TESTS=ON (the fuzz targets "
      "and their smoke runs are part of the test suite, in tests/fuzz)")
  endif()
  set(GRASPCTL_SANITIZE ON CACHE BOOL
    "Build with AddressSanitizer and UndefinedBehaviorSanitizer" FORCE)
endif()

set(GRASPCTL_SANITIZER_ENV "")
if(GRASPCTL_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang|GNU")
    message(FATAL_ERROR "GRASPCTL_SANITIZE needs clang or gcc, not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # on every target from here down, so that nothing is linked without the runtime it needs;
  # frame pointers and line tables give reports whole stacks with file and line (line tables
  # only: full debug information would double the build's time)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    set(debug_lines -gline-tables-only)
  else()
    set(debug_lines -g1)
  endif()
  # UndefinedBehaviorSanitizer without three checks that AddressSanitizer does better and that
  # made the controller's fixed-size Eigen arithmetic 4.7 times slower (22.2 s against 4.7 s for
  # three controller tests, measured; without them graspctl's own code dominated every sanitized
  # trial): null (a null dereference is a fault that AddressSanitizer reports with its stack),
  # object-size (AddressSanitizer checks every access against the bounds of its object) and
  # alignment (x86-64 faults only on the aligned vector loads, and AddressSanitizer reports the
  # fault)
  set(GRASPCTL_SANITIZER_FLAGS -fsanitize=address,undefined
    -fno-sanitize=null,object-size,alignment -fno-sanitize-recover=all
    -fno-omit-frame-pointer ${debug_lines})
  add_compile_options(${GRASPCTL_SANITIZER_FLAGS})
  add_link_options(${GRASPCTL_SANITIZER_FLAGS})
  # after the build type's flags on the command line, so this level is the one that counts
  set(GRASPCTL_SANITIZE_OPTIMIZE "-O1" CACHE STRING
    "Optimisation level of the sanitizer build (the last -O on the command line wins)")
  if(GRASPCTL_SANITIZE_OPTIMIZE)
    add_compile_options(${GRASPCTL_SANITIZE_OPTIMIZE})
  endif()

  # the run-time options of every test (and of the graspctl processes the tests start). Every
  # report also goes to a file of its own under GRASPCTL_SANITIZER_REPORTS (PREFIX.PID): a test
  # that expects a failing exit status from the graspctl it starts would not notice that a
  # sanitizer ended it, so scripts/run-tests fails when any report file exists. The property
  # tests run a tenth of their seeded cases (GRASPCTL_PROPERTY_SCALE, tests/controller/
  # property.hpp): the Release pass runs them all, and the code they walk is the same; here the
  # controller's fixed-size Eigen arithmetic still runs about 9 times slower than in Release
  set(GRASPCTL_LSAN_SUPPRESSIONS "${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan.supp")
  set(GRASPCTL_SANITIZER_REPORTS "${CMAKE_BINARY_DIR}/sanitizer-reports")
  set(report "log_path=${GRASPCTL_SANITIZER_REPORTS}/report")
  set(GRASPCTL_SANITIZER_ENV
    "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=0:${report}"
    "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:${report}"
    "LSAN_OPTIONS=suppressions=${GRASPCTL_LSAN_SUPPRESSIONS}:print_suppressions=0"
    "GRASPCTL_PROPERTY_SCALE=0.1")
  # reports name functions, files and lines (Debian: llvm-14)
  find_program(GRASPCTL_LLVM_SYMBOLIZER NAMES llvm-symbolizer-14 llvm-symbolizer
    PATHS /usr/lib/llvm-14/bin)
  if(GRASPCTL_LLVM_SYMBOLIZER)
    list(APPEND GRASPCTL_SANITIZER_ENV "ASAN_SYMBOLIZER_PATH=${GRASPCTL_LLVM_SYMBOLIZER}")
  endif()
  # the same for a shell (scripts/run-tests, tests/fuzz/long-run.sh, a run by hand):
  # source BUILD_DIR/sanitizer-environment.sh
  set(exports "# the run-time options of the sanitizers of this build (cmake/GraspctlSanitizers.cmake)\n")
  foreach(pair IN LISTS GRASPCTL_SANITIZER_ENV)
    string(APPEND exports "export \"${pair}\"\n")
  endforeach()
  string(APPEND exports "export GRASPCTL_SANITIZER_REPORTS=\"${GRASPCTL_SANITIZER_REPORTS}\"\n")
  file(WRITE "${CMAKE_BINARY_DIR}/sanitizer-environment.sh" "${exports}")
  file(MAKE_DIRECTORY "${GRASPCTL_SANITIZER_REPORTS}")
endif()
