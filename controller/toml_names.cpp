#include "controller/toml_names.hpp"

#include <fmt/format.h>

#include <cmath>

namespace graspctl {

std::string toml_type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date or time";
  }
}

TomlNumber toml_number(const toml::node& node) {
  TomlNumber out;
  if (const auto* f = node.as_floating_point()) {
    out.value = f->get();
    if (!std::isfinite(out.value))
      out.problem = fmt::format("expected a finite number, found {}", out.value);
    return out;
  }
  if (const auto* i = node.as_integer()) {
    const std::int64_t v = i->get();
    if (v > kLargestExactInteger || v < -kLargestExactInteger) {
      out.problem = fmt::format(
          "{} is an integer beyond 2^53 ({}), which no number of graspctl reaches and which a "
          "number cannot hold exactly",
          v, kLargestExactInteger);
      return out;
    }
    out.value = static_cast<double>(v);
    return out;
  }
  out.problem = fmt::format("expected a number, found {}", toml_type_name(node));
  return out;
}

}  // namespace graspctl
