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
# whether the binary under test has MuJoCo: without it, --engine mujoco must be refused
if(GRASPCTL_HAVE_MUJOCO)
  target_compile_definitions(sim_cli_tests PRIVATE GRASPCTL_TEST_HAS_MUJOCO=1)
else()
  target_compile_definitions(sim_cli_tests PRIVATE GRASPCTL_TEST_HAS_MUJOCO=0)
endif()
if(GRASPCTL_HAVE_MUJOCO)
  graspctl_test(sim_mujoco_tests
    SOURCES mujoco_scene_test.cpp
    DEPENDS graspctl::sim fmt::fmt Threads::Threads)
  graspctl_test(sim_mujoco_cli_tests
    SOURCES mujoco_cli_test.cpp
    DEPENDS graspctl_test_support nlohmann_json::nlohmann_json SQLite::SQLite3
    LABELS integration)
endif()
