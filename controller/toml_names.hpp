#pragma once
//! How an input file's TOML value is named in error messages ("expected a number, found a
//! string") and how a number is read from it, the same for every reader of a graspctl input file
//! (hand model, object catalogue, campaign).

#include <toml++/toml.h>

#include <cstdint>
#include <string>

namespace graspctl {

//! "a string", "an integer", "a number", "a boolean", "an array", "a table" or "a date or time".
std::string toml_type_name(const toml::node& node);

//! The largest integer every smaller one of which a double holds exactly: 2^53.
inline constexpr std::int64_t kLargestExactInteger = std::int64_t{1} << 53;

//! A TOML value read as a number: its value, or why it is not one that graspctl takes.
struct TomlNumber {
  double value = 0.0;
  std::string problem;  //!< empty when value holds the file's number exactly
};

//! A finite floating-point value as it is, an integer of at most 2^53 in magnitude as its exact
//! double; anything else is a problem ("expected a number, found a string", "expected a finite
//! number, found nan", "9223372036854775807 is an integer beyond 2^53, ..."), never a value that
//! differs from the file's.
TomlNumber toml_number(const toml::node& node);

}  // namespace graspctl
