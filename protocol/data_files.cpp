#include "protocol/data_files.hpp"

#include <cstdlib>
#include <system_error>

namespace graspctl {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("GRASPCTL_DATA_DIR"); env != nullptr && *env != '\0')
    return env;
#ifdef GRASPCTL_SOURCE_DATA_DIR
  if (std::filesystem::exists(GRASPCTL_SOURCE_DATA_DIR)) return GRASPCTL_SOURCE_DATA_DIR;
#endif
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return exe.parent_path().parent_path() / "share" / "graspctl";
  return "data";
}

const HandModel& default_hand_model() {
  static const HandModel kModel = HandModel::from_file(data_dir() / "hands" / "dlr_hit2.toml");
  return kModel;
}

}  // namespace graspctl
