#pragma once
//! What a named trial parameter is, and the part of the registry every backend shares: the
//! controller's parameters (controller.NAME, or NAME alone), the checks of a value against a
//! parameter's range, and the refusal of the names a hand cannot honour. The full registry, with
//! the simulated world's, the script's and the object's parameters, is sim/trial_parameters.hpp.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "controller/controller_params.hpp"

namespace graspctl {

//! What a trial parameter acts on.
enum class ParameterGroup : std::uint8_t {
  kController = 0,  //!< the grasp controller (ControllerParams)
  kPhysics = 1,     //!< the simulated world (sim::PhysicsParams)
  kTrial = 2,       //!< the trial's script and variability (TrialOptions)
  kObject = 3,      //!< the trial's object (ObjectModel), over the catalogue's value
};

//! "controller", "physics", "trial" or "object": the prefix of the qualified names.
const char* to_string(ParameterGroup group) noexcept;

//! One named parameter of a trial.
struct TrialParameter {
  std::string name;  //!< qualified: "controller.closing_speed", "physics.table_friction"
  ParameterGroup group = ParameterGroup::kController;
  std::string_view unit;     //!< SI; "-" for a ratio, "cycles" for a count
  std::string_view meaning;  //!< one line
  ParameterRange range;      //!< the values it may take
  bool whole = false;        //!< a count or a mode: whole numbers only
  //! its value when nothing overrides it; empty for the object's parameters, whose default is
  //! the catalogue's value for the trial's object
  std::optional<double> default_value;
  std::string_view source;  //!< why the range is what it is
  //! the field's name in ControllerParams (the controller's parameters only)
  std::string_view controller_name;

  //! Whether a trial on a hand (real or emulated) can honour it: only the controller's.
  bool on_hand() const noexcept { return group == ParameterGroup::kController; }
};

//! Overrides by name, in SI units, applied in order (a later one of the same name wins).
using ParameterValues = std::vector<std::pair<std::string, double>>;

//! A parameter of group, called "GROUP.field", with what every parameter has.
TrialParameter described_parameter(ParameterGroup group, std::string_view field,
                                   std::string_view unit, std::string_view meaning,
                                   ParameterRange range, std::string_view source);

//! The controller's parameters, in ControllerParams' order.
const std::vector<TrialParameter>& controller_parameters();

//! The controller parameter called name (controller.NAME or the bare NAME); null if none.
const TrialParameter* find_controller_parameter(std::string_view name) noexcept;

//! Throws ConfigError for name, unknown in registry (listing what its group has), or a
//! threshold of the success criterion.
[[noreturn]] void refuse_unknown_parameter(std::string_view name,
                                           const std::vector<TrialParameter>& registry);

//! Throws ConfigError naming the parameter for a non-finite value, a fraction for a whole
//! number, or a value outside the range (naming the value and the range).
void check_parameter_value(const TrialParameter& parameter, double value);

//! Checks every controller override (a name without a group, or controller.NAME) and applies it
//! to params; the other groups' overrides are left for world_parameters() to refuse. Throws
//! ConfigError for the first bad one.
void apply_controller_parameters(const ParameterValues& values, ControllerParams& params);

//! The names of the overrides that only a simulated world can honour (every group but the
//! controller), in order, once each.
std::vector<std::string> world_parameters(const ParameterValues& values);

//! "[0.05, 1.5]", or with the unit "(0, 0.2) m" (no unit for "-").
std::string range_text(const TrialParameter& parameter);

}  // namespace graspctl
