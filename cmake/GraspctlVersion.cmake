# The version string names the git commit the program was built from ("-dirty" when the work tree
# had changes). It is re-read at every build, so that the binary never names a stale commit.
set(GRASPCTL_VERSION_IN "${CMAKE_CURRENT_LIST_DIR}/version.cpp.in")
set(GRASPCTL_VERSION_CPP "${CMAKE_BINARY_DIR}/generated/version.cpp")
add_custom_target(graspctl_version_file
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DIN=${GRASPCTL_VERSION_IN}
          -DOUT=${GRASPCTL_VERSION_CPP} -DVERSION=${PROJECT_VERSION}
          -P "${CMAKE_CURRENT_LIST_DIR}/GraspctlWriteVersion.cmake"
  BYPRODUCTS ${GRASPCTL_VERSION_CPP}
  COMMENT "Reading the git commit for --version")
