graspctl_test(trials_tests
  SOURCES campaign_test.cpp quality_summary_test.cpp runner_test.cpp statistics_test.cpp
    sweep_test.cpp campaign_number_test.cpp
  DEPENDS graspctl::trials graspctl_test_support fmt::fmt nlohmann_json::nlohmann_json
  # 36 grasp plans, seconds each under the sanitizers (Release pass only)
  LONG Campaign.EveryPaperObjectGraspCanBePlanned)
# the engines' cross-check from known pairs (no database, no simulation)
graspctl_test(engine_agreement_tests
  SOURCES engine_agreement_test.cpp
  DEPENDS graspctl::trials nlohmann_json::nlohmann_json)
graspctl_test(trials_cli_tests
  SOURCES campaign_cli_test.cpp quality_cli_test.cpp sweep_cli_test.cpp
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
# whole trials through the CAN link on the in-process virtual bus
graspctl_test(can_link_tests
  SOURCES can_link_test.cpp
  DEPENDS graspctl::trials Threads::Threads
  # several whole simulated trials side by side (Release pass only)
  LONG CanLink.TrialsSideBySide*)
# what trials through a hand link record (blow-ups, ODE messages)
graspctl_test(link_records_tests
  SOURCES link_records_test.cpp
  DEPENDS graspctl::trials Threads::Threads)

# the real-hand path builds and links without ODE: a program that links graspctl::hand_trial
# alone runs a trial through the CAN driver and the emulator, and check_no_ode.cmake fails if ODE
# is in its configured link graph, among the shared libraries it needs or among its symbols
graspctl_test(hand_trial_without_ode_tests
  SOURCES hand_trial_without_ode_test.cpp
  DEPENDS graspctl::hand_trial)
graspctl_link_closure(hand_trial_links hand_trial_without_ode_tests)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/hand_trial_links.txt" "${hand_trial_links}")
add_test(NAME hand_trial_links_without_ode
  COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:hand_trial_without_ode_tests>"
    "-DLINKS_FILE=${CMAKE_CURRENT_BINARY_DIR}/hand_trial_links.txt"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/check_no_ode.cmake")
set_tests_properties(hand_trial_links_without_ode PROPERTIES LABELS unit)
