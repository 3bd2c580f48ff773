#pragma once
//! The files the console exports to: a default name after the campaign and what is shown, and
//! the check of a path typed at the prompt.

#include <string>
#include <string_view>

namespace graspctl::tui {

//! "CAMPAIGN[-WHAT].EXT" in letters, digits, '.', '_' and '-': the filter's conditions (or a
//! map's setting) spelled out, e.g. "fig5-mini-outcome_failure-strategy_adaptive.csv".
std::string export_file_name(std::string_view campaign, std::string_view what,
                             std::string_view extension);

//! Throws ConfigError naming the path when it is empty, does not end in the extension, or its file
//! name has characters other than letters, digits and . _ - + = , @ (what a stray key would type
//! into a name).
void check_export_path(const std::string& path, std::string_view extension, std::string_view what);

}  // namespace graspctl::tui
