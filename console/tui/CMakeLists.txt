# The ncurses operator console (graspctl console): terminal, panes, workers.
graspctl_library(console_tui
  SOURCES app.cpp campaigns_pane.cpp canvas.cpp filter.cpp guide.cpp list_view.cpp live_pane.cpp
          line_editor.cpp log.cpp campaign_run.cpp map_image.cpp quality_image.cpp run_estimate.cpp table_view.cpp export_path.cpp map_pane.cpp query_pane.cpp storage_source.cpp
          terminal.cpp verdict_form.cpp workers.cpp
  DEPENDS graspctl::trials graspctl::sim graspctl::storage graspctl::render Threads::Threads
  PRIVATE_DEPENDS graspctl_curses fmt::fmt)
