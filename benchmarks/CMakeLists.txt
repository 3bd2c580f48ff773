# Google Benchmark programs: speed and memory are measured here, never asserted in tests.
# graspctl_benchmark(NAME SOURCES... DEPENDS targets...)
function(graspctl_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} graspctl_options benchmark::benchmark
    benchmark::benchmark_main)
endfunction()

# the fixtures that tests share (tests/support), also when the tests are not built
if(NOT TARGET graspctl_test_fixtures)
  add_subdirectory("${PROJECT_SOURCE_DIR}/tests/support" "${CMAKE_CURRENT_BINARY_DIR}/test_support")
endif()

foreach(folder controller sim drivers storage render trials console cluster)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt")
    add_subdirectory(${folder})
  endif()
endforeach()
