graspctl_test(trials_tests
  SOURCES campaign_test.cpp runner_test.cpp statistics_test.cpp sweep_test.cpp
  DEPENDS graspctl::trials graspctl_test_support fmt::fmt nlohmann_json::nlohmann_json)
graspctl_test(trials_cli_tests
  SOURCES campaign_cli_test.cpp sweep_cli_test.cpp
  DEPENDS graspctl::trials graspctl_test_support fmt::fmt nlohmann_json::nlohmann_json
  SQLite::SQLite3
  LABELS integration
  # whole campaigns of simulated trials (Release pass only)
  LONG CampaignCli.KilledCampaignResumes* SweepCli.ASweepRuns*)
graspctl_test(hand_trial_tests
  SOURCES hand_trial_test.cpp
  DEPENDS graspctl::trials graspctl_test_support)
graspctl_test(hand_campaign_cli_tests
  SOURCES hand_campaign_cli_test.cpp ../support/operator_terminal.cpp
  DEPENDS graspctl::storage graspctl_test_support nlohmann_json::nlohmann_json
  LABELS integration)
# its own program: the allocation counter replaces the global operator new
graspctl_test(hand_trial_alloc_tests
  SOURCES hand_trial_alloc_test.cpp
  DEPENDS graspctl::trials graspctl_allocation_counter)
# what trials through a hand link record (blow-ups, ODE messages)
graspctl_test(link_records_tests
  SOURCES link_records_test.cpp
  DEPENDS graspctl::trials Threads::Threads)
