# Campaigns, the trial runner and the statistics of the summaries (graspctl::trials), and the
# real-hand trial with the CAN link (graspctl::hand_trial), which builds and links without ODE.
graspctl_library(hand_trial
  SOURCES hand_trial.cpp can_link.cpp
  DEPENDS graspctl::controller graspctl::protocol graspctl::drivers
  PRIVATE_DEPENDS fmt::fmt Threads::Threads)
graspctl_library(trials
  SOURCES backend.cpp campaign.cpp campaign_start.cpp engine_agreement.cpp runner.cpp quality_summary.cpp statistics.cpp
  DEPENDS graspctl::controller graspctl::protocol graspctl::hand_trial graspctl::sim
    graspctl::storage nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS fmt::fmt PkgConfig::TOMLPLUSPLUS Threads::Threads)
