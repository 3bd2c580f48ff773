#pragma once
//! How an input file's TOML value is named in error messages ("expected a number, found a
//! string"), the same for every reader of a graspctl input file (hand model, campaign).

#include <toml++/toml.h>

#include <string>

namespace graspctl {

//! "a string", "an integer", "a number", "a boolean", "an array", "a table" or "a date or time".
std::string toml_type_name(const toml::node& node);

}  // namespace graspctl
