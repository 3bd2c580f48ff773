graspctl_test(render_tests
  SOURCES image_test.cpp canvas_test.cpp success_map_test.cpp trace_plot_test.cpp snapshot_test.cpp
  DEPENDS graspctl::render fmt::fmt)
