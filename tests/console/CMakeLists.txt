graspctl_test(console_tests
  SOURCES cli_test.cpp campaign_interrupt_test.cpp approach_cli_test.cpp
  DEPENDS graspctl_test_support graspctl::storage
  LABELS integration)

# the ncurses console: its parts on their own, and the whole console under tmux
graspctl_test(console_tui_tests
  SOURCES tui_console_test.cpp tui_real_hand_tmux_test.cpp tui_operator_tmux_test.cpp
          tui_session_tmux_test.cpp
          tui_fixture.cpp tui_tmux.cpp
  DEPENDS graspctl_test_support graspctl_test_builders graspctl::storage fmt::fmt
  LABELS integration
  # an operator's whole session, campaign run and all, under tmux (Release pass only)
  LONG *Session.AnOperatorsSession*)
graspctl_test(console_tui_unit_tests
  SOURCES tui_parts_test.cpp tui_real_hand_test.cpp
  DEPENDS graspctl::console_tui graspctl_test_support)

# the trial's --snapshot and --plot pictures, from a real simulated trial
graspctl_test(console_trial_picture_tests
  SOURCES trial_pictures_test.cpp
  DEPENDS graspctl::console graspctl::render graspctl_test_support
  LABELS integration)
