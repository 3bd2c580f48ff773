#include "protocol/trial_parameters.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "controller/errors.hpp"

namespace graspctl {
namespace {

// the success criterion's thresholds: they judge a trial, they are not parameters of the model
constexpr std::array<std::string_view, 4> kCriteria = {
    "trial.min_lift_fraction", "trial.max_tilt", "trial.max_lift_rotation", "trial.max_hold_slip"};

std::vector<TrialParameter> build_controller() {
  std::vector<TrialParameter> out;
  const ControllerParams defaults;
  for (const ControllerParamInfo& c : ControllerParams::info()) {
    TrialParameter p = described_parameter(ParameterGroup::kController, c.name, c.unit, c.meaning,
                                           c.range, c.source);
    p.whole = c.whole;
    p.default_value = defaults.get(c.name);
    p.controller_name = c.name;
    out.push_back(std::move(p));
  }
  return out;
}

std::string with_unit(std::string text, std::string_view unit) {
  if (unit != "-") text += fmt::format(" {}", unit);
  return text;
}

}  // namespace

const char* to_string(ParameterGroup group) noexcept {
  switch (group) {
    case ParameterGroup::kController:
      return "controller";
    case ParameterGroup::kPhysics:
      return "physics";
    case ParameterGroup::kTrial:
      return "trial";
    case ParameterGroup::kObject:
      return "object";
  }
  return "unknown";
}

TrialParameter described_parameter(ParameterGroup group, std::string_view field,
                                   std::string_view unit, std::string_view meaning,
                                   ParameterRange range, std::string_view source) {
  TrialParameter p;
  p.name = fmt::format("{}.{}", to_string(group), field);
  p.group = group;
  p.unit = unit;
  p.meaning = meaning;
  p.range = range;
  p.source = source;
  return p;
}

const std::vector<TrialParameter>& controller_parameters() {
  static const std::vector<TrialParameter> kAll = build_controller();
  return kAll;
}

const TrialParameter* find_controller_parameter(std::string_view name) noexcept {
  const bool bare = name.find('.') == std::string_view::npos;
  for (const TrialParameter& p : controller_parameters())
    if (bare ? p.controller_name == name : p.name == name) return &p;
  return nullptr;
}

void refuse_unknown_parameter(std::string_view name, const std::vector<TrialParameter>& registry) {
  const auto dot = name.find('.');
  if (dot == std::string_view::npos) {
    std::string list;
    for (const ControllerParamInfo& c : ControllerParams::info())
      list += fmt::format("{}{}", list.empty() ? "" : ", ", c.name);
    throw ConfigError(fmt::format(
        "parameter '{}': unknown (a name without a group is a controller parameter: {}; the "
        "others are physics.NAME, trial.NAME and object.NAME, see graspctl parameters)",
        name, list));
  }
  if (std::find(kCriteria.begin(), kCriteria.end(), name) != kCriteria.end())
    throw ConfigError(fmt::format(
        "parameter '{}': a threshold of the success criterion, not a parameter of the model; "
        "it cannot be overridden or swept",
        name));
  const std::string_view group = name.substr(0, dot);
  std::string list;
  for (const TrialParameter& p : registry)
    if (group == to_string(p.group)) list += fmt::format("{}{}", list.empty() ? "" : ", ", p.name);
  if (list.empty())
    throw ConfigError(fmt::format(
        "parameter '{}': unknown group '{}' (expected controller.NAME, physics.NAME, trial.NAME "
        "or object.NAME; graspctl parameters lists them all)",
        name, group));
  throw ConfigError(
      fmt::format("parameter '{}': unknown (the {} parameters: {})", name, group, list));
}

void check_parameter_value(const TrialParameter& p, double value) {
  if (!std::isfinite(value))
    throw ConfigError(
        fmt::format("parameter {}: expected a finite number, found {}", p.name, value));
  if (p.whole && value != std::floor(value))
    throw ConfigError(
        fmt::format("parameter {}: expected a whole number, found {}", p.name, value));
  if (!p.range.contains(value))
    throw ConfigError(
        fmt::format("parameter {}: {} is outside its range {}", p.name, value, range_text(p)));
}

void apply_controller_parameters(const ParameterValues& values, ControllerParams& params) {
  for (const auto& [name, value] : values) {
    const bool bare = name.find('.') == std::string::npos;
    if (!bare && !name.starts_with("controller.")) continue;
    const TrialParameter* p = find_controller_parameter(name);
    if (p == nullptr) refuse_unknown_parameter(name, controller_parameters());
    check_parameter_value(*p, value);
    params.set(p->controller_name, value);
  }
}

std::vector<std::string> world_parameters(const ParameterValues& values) {
  std::vector<std::string> out;
  for (const auto& [name, value] : values) {
    if (find_controller_parameter(name) == nullptr &&
        std::find(out.begin(), out.end(), name) == out.end())
      out.push_back(name);
  }
  return out;
}

std::string range_text(const TrialParameter& parameter) {
  return with_unit(parameter.range.text(), parameter.unit);
}

}  // namespace graspctl
