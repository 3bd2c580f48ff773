#include "protocol/trial_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "controller/errors.hpp"

namespace graspctl {

double max_offset(const HandModel& hand) noexcept {
  double widest = 0.0;
  for (int f = 0; f < hand.finger_count(); ++f)
    widest = std::max(widest, hand.open_half_width(f));
  return widest;
}

TrialPlan plan_trial(const TrialSpec& spec, const HandModel& hand, const ObjectCatalogue& objects,
                     ApplyOverrides apply) {
  TrialPlan t;
  t.object = &objects.get(spec.object);
  hand.form(spec.form);
  const double reach = max_offset(hand);
  if (!(std::abs(spec.offset_x) <= reach && std::abs(spec.offset_y) <= reach))
    throw ConfigError(
        fmt::format("offset ({:.1f}, {:.1f}) mm is outside the hand's reach (at most {:.0f} mm "
                    "along each axis)",
                    spec.offset_x * 1e3, spec.offset_y * 1e3, reach * 1e3));
  // every override is checked (name, range) here, before anything runs; the controller's act on
  // its parameters, the others on what the backend builds
  apply(spec.params, t.params);
  t.params.validate();
  t.plan =
      plan_grasp(hand, spec.form, spec.approach, expected_object(*t.object), plan_params(t.params));
  return t;
}

}  // namespace graspctl
