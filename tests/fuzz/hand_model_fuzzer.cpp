// Fuzz target: a hand model file (`graspctl hand-model --file F.toml`): parsing and checking the
// TOML, then what the program computes from any model it accepted: its reach, its mass, the open
// posture's half widths, and every finger's kinematics (fingertip position and Jacobian at its
// joints' lower limits, mid-range and upper limits). Grasp planning on a fuzzed model is left out:
// its search takes seconds per model in this build. Bad input may only ever be a graspctl::Error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "controller/errors.hpp"
#include "controller/hand_model.hpp"
#include "controller/kinematics.hpp"
#include "sim/trial.hpp"

namespace {

using namespace graspctl;

void require(bool condition) {
  if (!condition) std::abort();
}

void finger_kinematics(const FingerModel& finger) {
  for (const double s : {0.0, 0.5, 1.0}) {
    Eigen::Vector3d q;
    for (int j = 0; j < kDofPerFinger; ++j) {
      const JointLimits& l = finger.joints[static_cast<std::size_t>(j)];
      q(j) = l.lower + s * (l.upper - l.lower);
    }
    // an accepted model has finite geometry: so has every posture within its limits
    require(fingertip_position(finger, q).allFinite());
    require(fingertip_jacobian(finger, q).allFinite());
    require(clamp_to_joint_limits(finger, q).isApprox(q));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const HandModel hand = HandModel::from_toml(text, "fuzz.toml");
    require(max_offset(hand) > 0.0);
    require(hand.total_mass() > 0.0);
    for (int f = 0; f < hand.finger_count(); ++f) {
      (void)hand.open_half_width(f);
      finger_kinematics(hand.fingers()[static_cast<std::size_t>(f)]);
    }
    for (const FingerForm& form : hand.forms())
      (void)hand.form(form.id);
  } catch (const Error&) {
    // refused with a message: what bad input must get
  }
  return 0;
}
