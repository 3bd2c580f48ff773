# Every dependency is a Debian 12 package, found through its CMake config or pkg-config.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(Qhull 8.0 REQUIRED)
set(CURSES_NEED_NCURSES TRUE)
set(CURSES_NEED_WIDE TRUE)
find_package(Curses REQUIRED)

# optional: campaigns across machines (graspctl-mpi, docs/cluster.md), Debian's libopenmpi-dev;
# without it everything else builds and graspctl-mpi refuses to run
find_package(MPI COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(STATUS "MPI not found: graspctl-mpi is built without it and refuses to run")
endif()

# optional: the second physics engine (engine = "mujoco", docs/simulation.md), Debian's
# libmujoco-dev; without it everything else builds and the engine is refused with a message
option(GRASPCTL_WITH_MUJOCO "Build the MuJoCo engine when MuJoCo is found" ON)
set(GRASPCTL_HAVE_MUJOCO OFF)
if(GRASPCTL_WITH_MUJOCO)
  find_package(mujoco QUIET)
  if(mujoco_FOUND)
    set(GRASPCTL_HAVE_MUJOCO ON)
  endif()
endif()
if(NOT GRASPCTL_HAVE_MUJOCO)
  message(STATUS "MuJoCo not used: the engine 'mujoco' is refused, 'ode' runs everything")
endif()

pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)

# one imported target for ncursesw, whatever FindCurses returned
if(NOT TARGET graspctl_curses)
  add_library(graspctl_curses INTERFACE)
  target_include_directories(graspctl_curses INTERFACE ${CURSES_INCLUDE_DIRS})
  target_link_libraries(graspctl_curses INTERFACE ${CURSES_LIBRARIES})
  target_compile_definitions(graspctl_curses INTERFACE NCURSES_WIDECHAR=1 _XOPEN_SOURCE_EXTENDED=1)
endif()

if(GRASPCTL_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GRASPCTL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
