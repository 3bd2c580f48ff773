# Campaigns, the trial runner and the statistics of the summaries.
graspctl_library(trials
  SOURCES backend.cpp campaign.cpp can_link.cpp hand_trial.cpp runner.cpp statistics.cpp
  DEPENDS graspctl::controller graspctl::sim graspctl::drivers graspctl::storage
  graspctl::render
  PRIVATE_DEPENDS fmt::fmt nlohmann_json::nlohmann_json PkgConfig::TOMLPLUSPLUS Threads::Threads)
