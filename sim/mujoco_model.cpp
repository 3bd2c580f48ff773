#include "sim/mujoco_model.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace graspctl::sim::mjcf {
namespace {

// the impedance of every equality and joint limit: as hard as MuJoCo allows, so that their
// reference acceleration (solref) alone says how fast a drift is corrected
constexpr double kHardImpedance = 0.9999;
// the impedance of every contact, constant over the penetration (so that the spring-damper
// mapping of contact_solref holds at any depth): the value MuJoCo's default reaches at 1 mm
constexpr double kContactImpedance = 0.95;
// how much less MuJoCo regularises friction (and the soft fingers' spin and roll) than the
// normal, whose softness gives way to a share of what loads it: harder friction than normal, as
// in ODE, whose friction rows are hard and only the normal soft (docs/simulation.md, "MuJoCo")
constexpr double kImpRatio = 10.0;
// ---- numbers in MJCF: every double printed so that it parses back to the same bits

std::string num(double x) {
  return fmt::format("{:.17g}", x);
}

std::string vec(const Eigen::Vector3d& v) {
  return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z());
}

std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", q.w(), q.x(), q.y(), q.z());
}

std::string pose_attributes(const Eigen::Isometry3d& t) {
  return fmt::format(R"(pos="{}" quat="{}")", vec(t.translation()), quat(t.linear()));
}

// ---- physics of the model

// A spring-damper (k [N/m], b [N s/m]) on the effective mass m [kg] that a contact moves, as
// MuJoCo's (time constant, damping ratio). With impedance d the penetration r then obeys
// r'' = -(b/m) r' - (k/m) r + (1 - d) a0 (a0: the acceleration without the contact), whatever d
// is. MuJoCo steps no time constant below two steps (its refsafe), so a stiffer contact is
// softened to that, keeping its damping ratio, as MuJoCo itself would.
Eigen::Vector2d contact_solref(double k, double b, double mass, double step) {
  const double time_constant = std::max(2.0 * mass / b, 2.0 * step);
  return {time_constant, b / (2.0 * std::sqrt(k * mass))};
}

// the effective mass of a contact between two bodies, their reduced mass; a body that the
// contact cannot move (the table, the scripted palm) is infinitely heavy [kg]
double reduced_mass(double a, double b) {
  if (!std::isfinite(a)) return b;
  if (!std::isfinite(b)) return a;
  return a * b / (a + b);
}

// principal inertia of a part of mass m about its centre, in the part's frame (ODE's formulas,
// so that both engines carry the same object) [kg m^2]
Eigen::Vector3d part_inertia(const ObjectPart& p, double m) {
  const double r = p.size.x();
  const double l = p.size.z();
  switch (p.shape) {
    case Shape::kBox: {
      const Eigen::Vector3d s2 = p.size.cwiseProduct(p.size);
      return m / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
    }
    case Shape::kSphere:
      return Eigen::Vector3d::Constant(0.4 * m * r * r);
    case Shape::kCylinder: {
      const double ixx = m * (0.25 * r * r + l * l / 12.0);
      return {ixx, ixx, 0.5 * m * r * r};
    }
    case Shape::kCapsule: {
      // the cylinder and the two caps, by volume, as dMassSetCapsuleTotal
      const double cylinder = r * r * l;
      const double caps = 4.0 / 3.0 * r * r * r;
      const double m1 = m * cylinder / (cylinder + caps);
      const double m2 = m - m1;
      const double ia =
          m1 * (0.25 * r * r + l * l / 12.0) + m2 * (0.4 * r * r + 0.375 * r * l + 0.25 * l * l);
      return {ia, ia, (0.5 * m1 + 0.4 * m2) * r * r};
    }
  }
  return Eigen::Vector3d::Zero();
}

// The mass that a contact on a finger moves: the distal link's, which carries the fingertip.
// (The fingertip's effective mass in its closing direction is 5 g with the distal joint free,
// from MuJoCo's mass matrix at four postures of the shipped hand, and more with the tendon
// holding the joint; the whole finger is 53 g.) [kg]
double fingertip_mass(const FingerModel& fm) {
  return fm.links[kLinksPerFinger - 1].mass;
}

// ---- the MJCF text

std::string rgba(const std::array<float, 4>& c) {
  return fmt::format("{} {} {} {}", c[0], c[1], c[2], c[3]);
}

// what one side of a contact pair is: its geom's name, friction and the mass it moves
struct PairSide {
  std::string geom;
  double friction = 0.5;
  double mass = std::numeric_limits<double>::infinity();  // [kg]
};

// Writes the MJCF of one scene. Every geom has contype = conaffinity = 0, so MuJoCo makes no
// pair of its own: the pairs that collide are listed, each with all of its parameters.
class MjcfWriter {
 public:
  MjcfWriter(const SceneSetup& setup, const PhysicsParams& physics, const std::vector<int>& fingers)
      : setup_(setup), hand_(*setup.hand), physics_(physics), fingers_(fingers) {}

  std::string write() {
    out_ += "<mujoco model=\"graspctl\">\n";
    write_options();
    out_ += "<worldbody>\n";
    out_ += R"(<geom name="table" type="plane" size="0 0 1" contype="0" conaffinity="0"/>)";
    out_ += "\n";
    write_palm();
    write_object();
    out_ += "</worldbody>\n";
    write_equalities();
    write_pairs();
    out_ += "</mujoco>\n";
    return std::move(out_);
  }

 private:
  void write_options() {
    const double h = physics_.step;
    out_ += R"(<compiler angle="radian" coordinate="local" inertiafromgeom="false"/>)";
    out_ += "\n";
    // Euler (2.2.2 has no implicitfast; joint damping is applied as a torque, as in ODE), the
    // elliptic cone (the soft finger's own friction model, and impratio needs it), Newton with a
    // tight tolerance (a handful of iterations per step, the same answer every time)
    out_ += fmt::format(
        R"(<option timestep="{}" gravity="0 0 {}" integrator="Euler" cone="elliptic" )"
        R"(impratio="{}" solver="Newton" jacobian="dense" iterations="100" tolerance="1e-10" )"
        R"(noslip_iterations="0"/>)",
        num(h), num(-physics_.gravity), num(kImpRatio));
    out_ += "\n";
    // every row there can be: the contacts, the weld, the tendons and both stops of every joint
    const int rows = 6 * kMaxContacts + 6 + kMaxFingers + 2 * kJointsPerFinger * kMaxFingers;
    // the solver's scratch memory, in numbers: a 5-finger grasp's steps used at most 3880 with
    // 44 rows and 4030 with 69 (Newton, dense), so this leaves a margin of 6 or more at every
    // row count; running out would end the process (mju_error)
    out_ += fmt::format(R"(<size nconmax="{}" njmax="{}" nstack="{}"/>)", kMaxContacts, rows,
                        50 * rows + 20000);
    out_ += "\n";
  }

  // the palm: a free body welded to the mocap body that the arm's script moves
  void write_palm() {
    const PalmModel& pm = hand_.palm();
    const Eigen::Isometry3d body = palm_body_pose(pm, setup_.world_T_palm);
    const Eigen::Vector3d s2 = pm.size.cwiseProduct(pm.size);
    const Eigen::Vector3d inertia =
        pm.mass / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
    out_ += fmt::format(R"(<body name="palm.target" mocap="true" {}/>)", pose_attributes(body));
    out_ += "\n";
    out_ += fmt::format(R"(<body name="palm" {}>)", pose_attributes(body));
    out_ += "\n<freejoint name=\"palm.free\"/>\n";
    out_ += fmt::format(R"(<inertial pos="0 0 0" mass="{}" diaginertia="{}"/>)", num(pm.mass),
                        vec(inertia));
    out_ += "\n";
    out_ += fmt::format(
        R"(<geom name="palm" type="box" size="{}" contype="0" conaffinity="0" rgba="{}"/>)",
        vec(0.5 * pm.size), rgba(kPalmColour));
    out_ += "\n";
    for (int f : fingers_)
      write_finger(f);
    out_ += "</body>\n";
  }

  // finger f: three link bodies, each in its centre-of-mass frame (z along the link), built
  // straight (qpos 0); the joints' axes make MuJoCo's qpos graspctl's q
  void write_finger(int f) {
    const FingerModel& fm = hand_.finger(f);
    const PalmModel& pm = hand_.palm();
    // the palm body sits half its thickness behind the palm frame
    const Eigen::Isometry3d body_T_base =
        Eigen::Translation3d(0, 0, 0.5 * pm.size.z()) * fm.palm_T_base;
    for (int l = 0; l < kLinksPerFinger; ++l) {
      const LinkModel& lm = fm.links[static_cast<std::size_t>(l)];
      Eigen::Isometry3d parent_T_link = Eigen::Isometry3d::Identity();
      if (l == 0) {
        parent_T_link = body_T_base * Eigen::Translation3d(0, 0, lm.com * lm.length);
      } else {
        const LinkModel& prev = fm.links[static_cast<std::size_t>(l - 1)];
        parent_T_link =
            Eigen::Translation3d(0, 0, (1.0 - prev.com) * prev.length + lm.com * lm.length) *
            Eigen::Isometry3d::Identity();
      }
      out_ +=
          fmt::format(R"(<body name="{}" {}>)", geom_name(f, l), pose_attributes(parent_T_link));
      out_ += "\n";
      out_ += fmt::format(R"(<inertial pos="0 0 0" mass="{}" diaginertia="{}"/>)", num(lm.mass),
                          vec(lm.inertia));
      out_ += "\n";
      write_joints(f, l);
      out_ += fmt::format(R"(<geom name="{}" type="capsule" pos="0 0 {}" size="{} {}" contype="0" )"
                          R"(conaffinity="0" rgba="{}"/>)",
                          geom_name(f, l), num((0.5 - lm.com) * lm.length), num(lm.radius),
                          num(0.5 * lm.length), rgba(kLinkColour));
      out_ += "\n";
      if (l == kLinksPerFinger - 1)
        out_ += fmt::format(
            R"(<geom name="{}" type="sphere" pos="0 0 {}" size="{}" contype="0" conaffinity="0" )"
            R"(rgba="{}"/>)",
            tip_name(f), num((1.0 - lm.com) * lm.length), num(fm.tip_radius), rgba(kTipColour));
    }
    for (int l = 0; l < kLinksPerFinger; ++l)
      out_ += "</body>\n";
  }

  // the hinges of link l, through its joint (com * length behind its centre of mass): abduction
  // about x then base flexion about the abducted y on the proximal link, medial and distal
  // flexion about y; joint damping is applied with the actuator torque, not here
  void write_joints(int f, int l) {
    const FingerModel& fm = hand_.finger(f);
    const LinkModel& lm = fm.links[static_cast<std::size_t>(l)];
    const std::string anchor = fmt::format("0 0 {}", num(-lm.com * lm.length));
    auto hinge = [&](int j, const char* axis, double lower, double upper, double armature) {
      out_ += fmt::format(
          R"(<joint name="{}" type="hinge" pos="{}" axis="{}" limited="true" range="{} {}" )"
          R"(armature="{}" damping="0" solreflimit="{} 1" solimplimit="{} {} 0.001 0.5 2"/>)",
          joint_name(f, j), anchor, axis, num(lower), num(upper), num(armature),
          num(physics_.joint_error_time), num(kHardImpedance), num(kHardImpedance));
      out_ += "\n";
    };
    const auto& js = fm.joints;
    if (l == 0) {
      hinge(0, "1 0 0", js[0].lower, js[0].upper, js[0].armature);
      hinge(1, "0 1 0", js[1].lower, js[1].upper, js[1].armature);
    } else if (l == 1) {
      hinge(2, "0 1 0", js[2].lower, js[2].upper, js[2].armature);
    } else {
      // the distal stops a little outside the coupled range, so the tendon (not a stop) keeps
      // the joint in place
      const double c = fm.distal_coupling;
      const double lo = std::min(c * js[2].lower, c * js[2].upper) - 0.1;
      const double hi = std::max(c * js[2].lower, c * js[2].upper) + 0.1;
      hinge(3, "0 1 0", lo, hi, 0.0);
    }
  }

  // the object: one free body in its centre-of-mass frame, its parts as geoms
  void write_object() {
    if (setup_.object == nullptr) return;
    const ObjectModel& o = *setup_.object;
    const MassProperties mp = object_mass(o);
    const Eigen::Isometry3d body = setup_.world_T_object * Eigen::Translation3d(mp.com);
    const Eigen::Matrix3d& i = mp.inertia;
    out_ += fmt::format(R"(<body name="object" {}>)", pose_attributes(body));
    out_ += "\n<freejoint name=\"object.free\"/>\n";
    out_ += fmt::format(R"(<inertial pos="0 0 0" mass="{}" fullinertia="{} {} {} {} {} {}"/>)",
                        num(o.mass), num(i(0, 0)), num(i(1, 1)), num(i(2, 2)), num(i(0, 1)),
                        num(i(0, 2)), num(i(1, 2)));
    out_ += "\n";
    for (std::size_t k = 0; k < o.parts.size(); ++k) {
      const ObjectPart& p = o.parts[k];
      const Eigen::Isometry3d t = Eigen::Translation3d(-mp.com) * p.base_T_part;
      std::string type;
      std::string size;
      switch (p.shape) {
        case Shape::kBox:
          type = "box";
          size = vec(0.5 * p.size);
          break;
        case Shape::kSphere:
          type = "sphere";
          size = num(p.size.x());
          break;
        case Shape::kCylinder:
          type = "cylinder";
          size = fmt::format("{} {}", num(p.size.x()), num(0.5 * p.size.z()));
          break;
        case Shape::kCapsule:
          type = "capsule";
          size = fmt::format("{} {}", num(p.size.x()), num(0.5 * p.size.z()));
          break;
      }
      out_ += fmt::format(
          R"(<geom name="{}" type="{}" size="{}" {} contype="0" conaffinity="0" rgba="{}"/>)",
          object_geom_name(k), type, size, pose_attributes(t), rgba(o.colour));
      out_ += "\n";
    }
    out_ += "</body>\n";
  }

  // the palm's weld to its target and each finger's tendon
  void write_equalities() {
    out_ += "<equality>\n";
    // the weld as stiff as MuJoCo steps, critically damped: the palm follows its target within
    // a step, as the kinematic palm of ODE does
    out_ += fmt::format(
        R"(<weld body1="palm" body2="palm.target" relpose="0 0 0 1 0 0 0" solref="{} 1" )"
        R"(solimp="{} {} 0.001 0.5 2"/>)",
        num(weld_time_constant(physics_)), num(kHardImpedance), num(kHardImpedance));
    out_ += "\n";
    // the tendon: distal = c * medial, corrected like every joint in joint_error_time
    for (int f : fingers_) {
      out_ += fmt::format(R"(<joint joint1="{}" joint2="{}" polycoef="0 {} 0 0 0" solref="{} 1" )"
                          R"(solimp="{} {} 0.001 0.5 2"/>)",
                          joint_name(f, 3), joint_name(f, 2), num(hand_.finger(f).distal_coupling),
                          num(physics_.joint_error_time), num(kHardImpedance), num(kHardImpedance));
      out_ += "\n";
    }
    out_ += "</equality>\n";
  }

  // ODE's filter: fingers touch the object, the table and other fingers (not their own links or
  // the palm); the palm touches the object; the object touches the table
  void write_pairs() {
    out_ += "<contact>\n";
    const double object_friction = setup_.object == nullptr       ? 0.0
                                   : setup_.object_friction > 0.0 ? setup_.object_friction
                                                                  : setup_.object->friction;
    const PairSide table{"table", physics_.table_friction};
    std::vector<PairSide> object;
    if (setup_.object != nullptr)
      for (std::size_t k = 0; k < setup_.object->parts.size(); ++k)
        object.push_back({object_geom_name(k), object_friction, setup_.object->mass});
    for (const PairSide& part : object)
      write_pair(table, part, false);
    const PairSide palm{"palm", 0.5};
    for (const PairSide& part : object)
      write_pair(palm, part, true);
    for (std::size_t a = 0; a < fingers_.size(); ++a) {
      for (const PairSide& side : finger_sides(fingers_[a])) {
        for (const PairSide& part : object)
          write_pair(side, part, true);
        write_pair(table, side, true);
        for (std::size_t b = a + 1; b < fingers_.size(); ++b)
          for (const PairSide& other : finger_sides(fingers_[b]))
            write_pair(side, other, true);
      }
    }
    out_ += "</contact>\n";
  }

  std::vector<PairSide> finger_sides(int f) const {
    const FingerModel& fm = hand_.finger(f);
    const double m = fingertip_mass(fm);
    std::vector<PairSide> out;
    for (int l = 0; l < kLinksPerFinger; ++l)
      out.push_back({geom_name(f, l), fm.friction, m});
    out.push_back({tip_name(f), fm.friction, m});
    return out;
  }

  // a pair with everything MuJoCo would otherwise mix from its geoms: a soft one (a finger or
  // the palm on anything) is a soft-finger contact with spinning and rolling friction
  void write_pair(const PairSide& a, const PairSide& b, bool soft) {
    const double mu = std::sqrt(a.friction * b.friction);
    const double mass = reduced_mass(a.mass, b.mass);
    const double spin = 2.0 / 3.0 * mu * physics_.finger_patch_radius;
    const double roll = physics_.finger_rolling_resistance;
    int condim = 3;
    if (soft && (spin > 0.0 || roll > 0.0)) condim = roll > 0.0 ? 6 : 4;
    const Eigen::Vector2d ref =
        soft ? contact_solref(physics_.finger_contact_stiffness, physics_.finger_contact_damping,
                              mass, physics_.step)
             : contact_solref(physics_.rigid_contact_stiffness, physics_.rigid_contact_damping,
                              mass, physics_.step);
    out_ += fmt::format(
        R"(<pair geom1="{}" geom2="{}" condim="{}" friction="{} {} {} {} {}" solref="{} {}" )"
        R"(solimp="{} {} 0.001 0.5 2" margin="0" gap="0"/>)",
        a.geom, b.geom, condim, num(mu), num(mu), num(std::max(spin, mjMINMU)),
        num(std::max(roll, mjMINMU)), num(std::max(roll, mjMINMU)), num(ref.x()), num(ref.y()),
        num(kContactImpedance), num(kContactImpedance));
    out_ += "\n";
  }

  const SceneSetup& setup_;
  const HandModel& hand_;
  const PhysicsParams& physics_;
  const std::vector<int>& fingers_;
  std::string out_;
};

}  // namespace

MassProperties object_mass(const ObjectModel& o) {
  double total_volume = 0.0;
  for (const ObjectPart& p : o.parts)
    total_volume += part_volume(p);
  MassProperties out;
  for (const ObjectPart& p : o.parts)
    out.com += part_volume(p) / total_volume * p.base_T_part.translation();
  for (const ObjectPart& p : o.parts) {
    const double m = o.mass * part_volume(p) / total_volume;
    const Eigen::Matrix3d& r = p.base_T_part.linear();
    const Eigen::Vector3d d = p.base_T_part.translation() - out.com;
    out.inertia += r * part_inertia(p, m).asDiagonal() * r.transpose() +
                   m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

std::string geom_name(int f, int l) {
  return fmt::format("f{}.l{}", f, l);
}

std::string tip_name(int f) {
  return fmt::format("f{}.tip", f);
}

std::string joint_name(int f, int j) {
  return fmt::format("f{}.j{}", f, j);
}

std::string object_geom_name(std::size_t i) {
  return fmt::format("object.{}", i);
}

double weld_time_constant(const PhysicsParams& physics) {
  return 2.0 * physics.step;
}

std::string write_model(const SceneSetup& setup, const PhysicsParams& physics,
                        const std::vector<int>& fingers) {
  return MjcfWriter(setup, physics, fingers).write();
}

}  // namespace graspctl::sim::mjcf
