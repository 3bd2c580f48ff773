graspctl_test(render_tests
  SOURCES image_test.cpp canvas_test.cpp success_map_test.cpp trace_plot_test.cpp snapshot_test.cpp
  DEPENDS graspctl::render graspctl::protocol fmt::fmt)

# graspctl export map|panel through the real binary, on database files
graspctl_test(render_export_tests
  SOURCES export_image_test.cpp
  DEPENDS graspctl::render graspctl::storage graspctl::sim graspctl::controller
  graspctl_test_support graspctl_test_builders
  LABELS integration)

