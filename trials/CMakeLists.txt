# Campaigns, the trial runner and the statistics of the summaries.
graspctl_library(trials
  DEPENDS graspctl::controller graspctl::sim graspctl::drivers graspctl::storage
  graspctl::render)
