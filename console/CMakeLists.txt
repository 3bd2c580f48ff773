# The top: the command line (subcommands) and the ncurses operator console, and the executable.
graspctl_library(console
  SOURCES cli.cpp "${GRASPCTL_VERSION_CPP}"
  DEPENDS graspctl::trials CLI11::CLI11 fmt::fmt)
add_dependencies(graspctl_console graspctl_version_file)

add_executable(graspctl main.cpp)
target_link_libraries(graspctl PRIVATE graspctl::console graspctl_options)
