#pragma once
//! Checks of command-line values that CLI11 does not make itself, shared by the commands, so that
//! a value that would be silently read otherwise (an empty name, a negative number wrapped into a
//! huge one) is refused with a message naming what was expected.

#include <CLI/CLI.hpp>

#include <string>

namespace graspctl {

//! Refuses an empty value: "expected WHAT, found an empty value".
CLI::Validator not_empty(const std::string& what);
//! A whole number from 1 up, written in decimal digits only.
CLI::Validator positive_whole_number();
//! A seed: a whole number from 0 to 2^63-1 (as in campaign files), decimal digits only.
CLI::Validator seed_value();

}  // namespace graspctl
