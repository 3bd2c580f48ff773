# The top: the command line (one console/cmd_*.cpp per command group) and the ncurses operator
# console, and the graspctl executable.
add_subdirectory(tui)
file(GLOB GRASPCTL_CONSOLE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM GRASPCTL_CONSOLE_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
graspctl_library(console
  SOURCES ${GRASPCTL_CONSOLE_SOURCES} "${GRASPCTL_VERSION_CPP}"
  DEPENDS graspctl::trials graspctl::render graspctl::console_tui CLI11::CLI11 fmt::fmt)
add_dependencies(graspctl_console graspctl_version_file)

add_executable(graspctl main.cpp)
target_link_libraries(graspctl PRIVATE graspctl::console graspctl_options)
