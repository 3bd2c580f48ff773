#include "console/db_option.hpp"

#include <cstdlib>

namespace graspctl {

void add_db_option(CLI::App& cmd, const std::shared_ptr<std::string>& path) {
  cmd.add_option("--db", *path,
                 "The trial database (default: $GRASPCTL_DB, else graspctl.db in the working "
                 "directory)");
}

std::filesystem::path resolve_db_path(const std::string& option_value) {
  if (!option_value.empty()) return option_value;
  if (const char* env = std::getenv("GRASPCTL_DB"); env != nullptr && *env != '\0') return env;
  return "graspctl.db";
}

}  // namespace graspctl
