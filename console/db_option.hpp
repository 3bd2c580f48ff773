#pragma once
//! The --db option every command that reads or writes the trial database takes: --db PATH, else
//! $GRASPCTL_DB, else graspctl.db in the working directory.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <string>

namespace graspctl {

//! Adds --db PATH to a command; the value lands in *path (empty when not given).
void add_db_option(CLI::App& cmd, const std::shared_ptr<std::string>& path);

//! The database path: the --db value if given, else $GRASPCTL_DB if set and not empty, else
//! graspctl.db in the working directory.
std::filesystem::path resolve_db_path(const std::string& option_value);

}  // namespace graspctl
