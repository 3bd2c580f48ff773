#include "protocol/data_files.hpp"

#include <cstdlib>
#include <system_error>

namespace graspctl {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("GRASPCTL_DATA_DIR"); env != nullptr && *env != '\0')
    return env;
  std::error_code ec;
#ifdef GRASPCTL_SOURCE_DATA_DIR
  // a folder this user may not look into is still the one: reading its files then says so,
  // naming the file, instead of an internal error here
  if (std::filesystem::exists(GRASPCTL_SOURCE_DATA_DIR, ec) || ec) return GRASPCTL_SOURCE_DATA_DIR;
#endif
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return exe.parent_path().parent_path() / "share" / "graspctl";
  return "data";
}

const HandModel& default_hand_model() {
  static const HandModel kModel = HandModel::from_file(data_dir() / "hands" / "dlr_hit2.toml");
  return kModel;
}

}  // namespace graspctl
