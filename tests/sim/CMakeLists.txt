graspctl_test(sim_tests
  SOURCES scene_test.cpp trial_test.cpp trial_parameters_test.cpp disturbance_test.cpp
  DEPENDS graspctl::sim fmt::fmt Threads::Threads)
graspctl_test(sim_cli_tests
  SOURCES trial_cli_test.cpp
  DEPENDS graspctl_test_support nlohmann_json::nlohmann_json
  LABELS integration
  # the physics' answers at the paper's offsets, several whole trials each (Release pass only;
  # the other tests here run the same command under the sanitizers)
  LONG TrialCli.ZeroOffsetTop* TrialCli.AdaptiveAbsorbs* TrialCli.AtThirty*
    TrialCli.CalibratedTwoFinger* TrialCli.PaperObjectsHold*)
