#pragma once
//! Runs campaigns for the console: the campaign runner of trials/ on the database file, with the
//! backend's trial function, reporting progress after every stored trial and a live view of one
//! trial at a time (the first worker free to show it), throttled to what a screen can show.

#include <filesystem>

#include "console/tui/data.hpp"

namespace graspctl::tui {

//! The run function of the console's run worker for the database at db. A new campaign from a
//! preset or a file is checked and stored first (the database is created if missing); an
//! existing one resumes. Trials run on every core; a stop lets the trials in progress finish.
CampaignRunFn make_campaign_runner(const std::filesystem::path& db);

}  // namespace graspctl::tui
