#pragma once
//! Where the shipped data files are found, and the shipped hand. The controller takes its hand
//! model from whoever calls it; finding files (environment variables, the executable's place) is
//! done here, above the real-time layer.

#include <filesystem>

#include "controller/hand_model.hpp"

namespace graspctl {

//! Where the shipped data files live: $GRASPCTL_DATA_DIR if set, else the data folder of the
//! source tree the program was built from, else ../share/graspctl beside the executable.
std::filesystem::path data_dir();

//! The default five-finger hand shipped in data/hands/ (loaded once, on the first call).
const HandModel& default_hand_model();

}  // namespace graspctl
