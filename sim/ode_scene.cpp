#include "sim/ode_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "controller/errors.hpp"
#include "sim/ode_support.hpp"

namespace graspctl::sim {
namespace {

// what a geom belongs to, for the contact filter and the torque sensors
enum class Owner : std::uint8_t { kTable, kPalm, kFinger, kObject };

struct GeomTag {
  Owner owner = Owner::kTable;
  int finger = -1;  // model index
  int link = -1;    // 0 proximal, 1 medial, 2 distal
};

// one contact on a finger link, remembered for the torque sensors
struct FingerContactRecord {
  int finger = -1;
  int link = -1;
  bool finger_is_body1 = true;
  bool with_object = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();       // from the finger towards the other geom
  Eigen::Vector3d link_origin = Eigen::Vector3d::Zero();  // the link body's position in the step
  double mu = 0.0;                                        // the contact's friction
  dJointFeedback* feedback = nullptr;
};

constexpr int kMaxContactsPerPair = 4;
constexpr std::size_t kMaxFingerContacts = 512;

Eigen::Vector3d to_eigen(const dReal* v) {
  return {v[0], v[1], v[2]};
}

Eigen::Matrix3d rotation_of(dBodyID b) {
  const dReal* r = dBodyGetRotation(b);
  Eigen::Matrix3d m;
  // ODE stores 3x4 row-major
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  return m;
}

void set_rotation(dBodyID b, const Eigen::Matrix3d& m) {
  dMatrix3 r = {m(0, 0), m(0, 1), m(0, 2), 0,       m(1, 0), m(1, 1),
                m(1, 2), 0,       m(2, 0), m(2, 1), m(2, 2), 0};
  dBodySetRotation(b, r);
}

void set_geom_offset(dGeomID g, const Eigen::Isometry3d& body_T_geom) {
  const Eigen::Vector3d p = body_T_geom.translation();
  dGeomSetOffsetPosition(g, p.x(), p.y(), p.z());
  const Eigen::Matrix3d& m = body_T_geom.linear();
  dMatrix3 r = {m(0, 0), m(0, 1), m(0, 2), 0,       m(1, 0), m(1, 1),
                m(1, 2), 0,       m(2, 0), m(2, 1), m(2, 2), 0};
  dGeomSetOffsetRotation(g, r);
}

Eigen::Isometry3d body_pose(dBodyID b) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation_of(b);
  t.translation() = to_eigen(dBodyGetPosition(b));
  return t;
}

Eigen::Isometry3d geom_pose(dGeomID g) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const dReal* r = dGeomGetRotation(g);
  t.linear() << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
  t.translation() = to_eigen(dGeomGetPosition(g));
  return t;
}

// soft contact: ERP and CFM from a stiffness and a damping (ODE manual)
void set_softness(dSurfaceParameters& s, double kp, double kd, double h) {
  s.mode |= dContactSoftERP | dContactSoftCFM;
  s.soft_erp = h * kp / (h * kp + kd);
  s.soft_cfm = 1.0 / (h * kp + kd);
}

constexpr std::array<const char*, kLinksPerFinger> kLinkNames = {"proximal", "medial", "distal"};

}  // namespace

// the ODE handles and the per-body bookkeeping of one scene
struct OdeScene::Impl {
  // destroyed in reverse order: contacts, space (geoms), world (bodies, joints), threading
  ThreadingPtr threading;
  WorldPtr world;
  SpacePtr space;
  JointGroupPtr contacts;

  dBodyID palm = nullptr;
  // each finger hangs from a kinematic mount of its own that moves exactly as the palm does: a
  // kinematic body joins the islands of everything jointed to it, so one shared palm would make
  // ODE solve the fingers as one constraint system even while nothing else couples them
  std::array<dBodyID, kMaxFingers> mount{};
  dBodyID object = nullptr;
  Eigen::Vector3d object_com = Eigen::Vector3d::Zero();  // base frame -> com offset
  double object_friction = 0.5;
  std::array<std::array<dBodyID, kLinksPerFinger>, kMaxFingers> links{};
  std::array<dJointID, kMaxFingers> base_joint{};  // universal: abduction, base flexion
  std::array<dJointID, kMaxFingers> medial_joint{};
  std::array<dJointID, kMaxFingers> distal_joint{};
  // the tendon: a gear pair between the proximal and the distal link, carried by the medial one
  std::array<dJointID, kMaxFingers> tendon{};

  // geom bookkeeping (tags are referenced by dGeomSetData, so they never move)
  std::vector<GeomTag> tags;
  struct Drawn {
    dGeomID geom;
    std::string body;
    std::array<float, 4> colour;
  };
  std::vector<Drawn> drawn;

  // per-step contacts on finger links, preallocated
  std::vector<dJointFeedback> feedback;
  std::vector<FingerContactRecord> records;
  // the palm's contacts with the object in the last step (for the grasp's quality)
  std::vector<ObjectContact> palm_records;

  // scripted palm motion
  Eigen::Vector3d palm_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d palm_angular_velocity = Eigen::Vector3d::Zero();
  int palm_steps_left = 0;
  Eigen::Isometry3d palm_target = Eigen::Isometry3d::Identity();

  double medial_q(int f) const { return -dJointGetHingeAngle(medial_joint[f]); }
  double distal_q(int f) const { return -dJointGetHingeAngle(distal_joint[f]); }
};

OdeScene::OdeScene(const SceneSetup& setup, const PhysicsParams& physics)
    : Scene(setup, physics), impl_(std::make_unique<Impl>()) {
  ensure_ode_thread();
  Impl& m = *impl_;
  m.threading.reset(dThreadingAllocateSelfThreadedImplementation());
  m.world.reset(dWorldCreate());
  dWorldSetStepThreadingImplementation(
      m.world.get(), dThreadingImplementationGetFunctions(m.threading.get()), m.threading.get());
  m.space.reset(dHashSpaceCreate(nullptr));
  dSpaceSetCleanup(m.space.get(), 1);
  m.contacts.reset(dJointGroupCreate(0));
  dWorldSetGravity(m.world.get(), 0, 0, -physics_.gravity);
  dWorldSetERP(m.world.get(), physics_.step / physics_.joint_error_time);
  dWorldSetCFM(m.world.get(), 1e-9);
  dWorldSetContactSurfaceLayer(m.world.get(), 0.0005);
  dWorldSetContactMaxCorrectingVel(m.world.get(), 0.5);

  // tags are pointed to by geoms: reserve so that they never move
  m.tags.reserve(64);
  m.feedback.resize(kMaxFingerContacts);
  m.records.reserve(kMaxFingerContacts);

  // the table: a plane at z = 0
  m.tags.push_back({Owner::kTable, -1, -1});
  dGeomID table = dCreatePlane(m.space.get(), 0, 0, 1, 0);
  dGeomSetData(table, &m.tags.back());

  build_palm(setup.world_T_palm);
  build_hand();
  build_object(setup);
  m.palm_target = setup.world_T_palm;
}

OdeScene::~OdeScene() {
  if (impl_ && impl_->world)
    dWorldSetStepThreadingImplementation(impl_->world.get(), nullptr, nullptr);
}

namespace {}  // namespace

void OdeScene::build_hand() {
  const Eigen::Isometry3d world_T_palm = palm_pose();
  for (int f : mounted_fingers())
    build_finger(f, world_T_palm);
  place_fingers(q_initial_);
  for (int f : mounted_fingers())
    couple_distal_joint(f);
}

// the palm: a kinematic box behind the palm frame's xy plane
void OdeScene::build_palm(const Eigen::Isometry3d& world_T_palm) {
  Impl& m = *impl_;
  const PalmModel& pm = hand_->palm();
  m.palm = dBodyCreate(m.world.get());
  dMass mass;
  dMassSetBoxTotal(&mass, pm.mass, pm.size.x(), pm.size.y(), pm.size.z());
  dBodySetMass(m.palm, &mass);
  dBodySetKinematic(m.palm);
  const Eigen::Isometry3d world_T_body = palm_body_pose(pm, world_T_palm);
  dBodySetPosition(m.palm, world_T_body.translation().x(), world_T_body.translation().y(),
                   world_T_body.translation().z());
  set_rotation(m.palm, world_T_body.linear());
  m.tags.push_back({Owner::kPalm, -1, -1});
  dGeomID palm_geom = dCreateBox(m.space.get(), pm.size.x(), pm.size.y(), pm.size.z());
  dGeomSetBody(palm_geom, m.palm);
  dGeomSetData(palm_geom, &m.tags.back());
  m.drawn.push_back({palm_geom, "palm", kPalmColour});
}

// finger f on a kinematic mount of its own that moves as the palm does (docs/simulation.md,
// Speed: each finger its own island until the object joins them), built at the straight
// posture so that ODE's joint angles are zero there
void OdeScene::build_finger(int f, const Eigen::Isometry3d& world_T_palm) {
  Impl& m = *impl_;
  dMass palm_mass;
  dBodyGetMass(m.palm, &palm_mass);
  const Eigen::Isometry3d world_T_body = palm_body_pose(hand_->palm(), world_T_palm);
  dBodyID mount = dBodyCreate(m.world.get());
  dBodySetMass(mount, &palm_mass);
  dBodySetKinematic(mount);
  dBodySetPosition(mount, world_T_body.translation().x(), world_T_body.translation().y(),
                   world_T_body.translation().z());
  set_rotation(mount, world_T_body.linear());
  m.mount[static_cast<std::size_t>(f)] = mount;
  const auto frames = finger_frames(*hand_, f, world_T_palm, Eigen::Vector3d::Zero());
  for (int l = 0; l < kLinksPerFinger; ++l)
    build_link(f, l, frames[static_cast<std::size_t>(l)]);
  build_finger_joints(f, frames);
}

// link l of finger f (a capsule; the distal one carries the fingertip sphere) at its frame
void OdeScene::build_link(int f, int l, const Eigen::Isometry3d& frame) {
  Impl& m = *impl_;
  const FingerModel& fm = hand_->finger(f);
  const LinkModel& lm = fm.links[static_cast<std::size_t>(l)];
  dBodyID b = dBodyCreate(m.world.get());
  // armature (reflected rotor inertia) adds to the link its actuator turns
  Eigen::Vector3d inertia = lm.inertia;
  if (l == 0) {
    inertia.x() += fm.joints[0].armature;
    inertia.y() += fm.joints[1].armature;
  } else if (l == 1) {
    inertia.y() += fm.joints[2].armature;
  }
  dMass mass;
  dMassSetParameters(&mass, lm.mass, 0, 0, 0, inertia.x(), inertia.y(), inertia.z(), 0, 0, 0);
  dBodySetMass(b, &mass);
  const Eigen::Isometry3d world_T_link = frame * Eigen::Translation3d(0, 0, lm.com * lm.length);
  dBodySetPosition(b, world_T_link.translation().x(), world_T_link.translation().y(),
                   world_T_link.translation().z());
  set_rotation(b, world_T_link.linear());
  m.links[static_cast<std::size_t>(f)][static_cast<std::size_t>(l)] = b;

  m.tags.push_back({Owner::kFinger, f, l});
  GeomTag* tag = &m.tags.back();
  dGeomID capsule = dCreateCapsule(m.space.get(), lm.radius, lm.length);
  dGeomSetBody(capsule, b);
  set_geom_offset(capsule,
                  Eigen::Isometry3d(Eigen::Translation3d(0, 0, (0.5 - lm.com) * lm.length)));
  dGeomSetData(capsule, tag);
  m.drawn.push_back({capsule,
                     fmt::format("{}.{}", fm.name, kLinkNames[static_cast<std::size_t>(l)]),
                     kLinkColour});
  if (l == kLinksPerFinger - 1) {
    // the fingertip: a sphere rigid in the distal link
    dGeomID tip = dCreateSphere(m.space.get(), fm.tip_radius);
    dGeomSetBody(tip, b);
    set_geom_offset(tip, Eigen::Isometry3d(Eigen::Translation3d(0, 0, (1.0 - lm.com) * lm.length)));
    dGeomSetData(tip, tag);
    m.drawn.push_back({tip, fm.name + ".tip", kTipColour});
  }
}

// abduction and base flexion: a universal joint on the mount (axis 1 on the palm, axis 2 on the
// link); the medial and distal joints: hinges. ODE measures the angles with the opposite sign to
// ours, so each stop is the negated other limit.
void OdeScene::build_finger_joints(int f, const std::array<Eigen::Isometry3d, 4>& frames) {
  Impl& m = *impl_;
  const FingerModel& fm = hand_->finger(f);
  const auto fs = static_cast<std::size_t>(f);
  const auto& lb = m.links[fs];
  const Eigen::Vector3d base_p = frames[0].translation();
  const Eigen::Vector3d base_x = frames[0].linear().col(0);
  const Eigen::Vector3d base_y = frames[0].linear().col(1);
  dJointID u = dJointCreateUniversal(m.world.get(), nullptr);
  dJointAttach(u, m.mount[fs], lb[0]);
  dJointSetUniversalAnchor(u, base_p.x(), base_p.y(), base_p.z());
  dJointSetUniversalAxis1(u, base_x.x(), base_x.y(), base_x.z());
  dJointSetUniversalAxis2(u, base_y.x(), base_y.y(), base_y.z());
  dJointSetUniversalParam(u, dParamLoStop, -fm.joints[0].upper);
  dJointSetUniversalParam(u, dParamHiStop, -fm.joints[0].lower);
  dJointSetUniversalParam(u, dParamLoStop2, -fm.joints[1].upper);
  dJointSetUniversalParam(u, dParamHiStop2, -fm.joints[1].lower);
  m.base_joint[fs] = u;
  auto hinge = [&](dBodyID parent, dBodyID child, const Eigen::Isometry3d& frame, double lower,
                   double upper) {
    dJointID h = dJointCreateHinge(m.world.get(), nullptr);
    dJointAttach(h, parent, child);
    const Eigen::Vector3d p = frame.translation();
    const Eigen::Vector3d y = frame.linear().col(1);
    dJointSetHingeAnchor(h, p.x(), p.y(), p.z());
    dJointSetHingeAxis(h, y.x(), y.y(), y.z());
    dJointSetHingeParam(h, dParamLoStop, -upper);
    dJointSetHingeParam(h, dParamHiStop, -lower);
    return h;
  };
  const JointLimits& med = fm.joints[2];
  m.medial_joint[fs] = hinge(lb[0], lb[1], frames[1], med.lower, med.upper);
  // the distal joint's stops sit a little outside the coupled range, so the tendon (not a stop)
  // keeps it in place
  const double c = fm.distal_coupling;
  const double lo = std::min(c * med.lower, c * med.upper) - 0.1;
  const double hi = std::max(c * med.lower, c * med.upper) + 0.1;
  m.distal_joint[fs] = hinge(lb[1], lb[2], frames[2], lo, hi);
}

// The tendon as the mechanism it stands for: a wheel on the proximal link at the medial axis
// meshes with a wheel on the distal link at the distal axis, both carried by the medial link.
// With radii in the ratio c : 1 the distal link turns by c times the medial joint
// (r1 (w_proximal - w_medial) + r2 (w_distal - w_medial) = 0 at the mesh point). One equality
// row (ODE's transmission joint, solved with every other constraint), so the medial actuator
// carries what loads the distal link within the same step. The wheels' phases count from the
// posture the fingers stand in now, which is a coupled one.
void OdeScene::couple_distal_joint(int f) {
  Impl& m = *impl_;
  const auto fi = static_cast<std::size_t>(f);
  dVector3 medial_anchor, distal_anchor, axis;
  dJointGetHingeAnchor(m.medial_joint[fi], medial_anchor);
  dJointGetHingeAnchor(m.distal_joint[fi], distal_anchor);
  dJointGetHingeAxis(m.distal_joint[fi], axis);
  dJointID gear = dJointCreateTransmission(m.world.get(), nullptr);
  dJointAttach(gear, m.links[fi][0], m.links[fi][2]);
  dJointSetTransmissionMode(gear, dTransmissionParallelAxes);
  dJointSetTransmissionRatio(gear, hand_->finger(f).distal_coupling);
  dJointSetTransmissionAnchor1(gear, medial_anchor[0], medial_anchor[1], medial_anchor[2]);
  dJointSetTransmissionAnchor2(gear, distal_anchor[0], distal_anchor[1], distal_anchor[2]);
  dJointSetTransmissionAxis(gear, axis[0], axis[1], axis[2]);
  m.tendon[fi] = gear;
}

void OdeScene::place_fingers(const FingerMatrix& q) {
  Impl& m = *impl_;
  const Eigen::Isometry3d world_T_palm = palm_pose();
  for (int f = 0; f < hand_->finger_count(); ++f) {
    if (!mounted(f)) continue;
    const FingerModel& fm = hand_->finger(f);
    const auto frames = finger_frames(*hand_, f, world_T_palm, q.col(f));
    for (int l = 0; l < kLinksPerFinger; ++l) {
      const LinkModel& lm = fm.links[static_cast<std::size_t>(l)];
      dBodyID b = m.links[static_cast<std::size_t>(f)][static_cast<std::size_t>(l)];
      const Eigen::Isometry3d t =
          frames[static_cast<std::size_t>(l)] * Eigen::Translation3d(0, 0, lm.com * lm.length);
      dBodySetPosition(b, t.translation().x(), t.translation().y(), t.translation().z());
      set_rotation(b, t.linear());
      dBodySetLinearVel(b, 0, 0, 0);
      dBodySetAngularVel(b, 0, 0, 0);
    }
  }
}

void OdeScene::build_object(const SceneSetup& setup) {
  if (setup.object == nullptr) return;
  Impl& m = *impl_;
  const ObjectModel& o = *setup.object;
  m.object_friction = setup.object_friction > 0.0 ? setup.object_friction : o.friction;
  // mass spread over the parts by volume
  const auto volume = part_volume;
  double total_volume = 0.0;
  for (const ObjectPart& p : o.parts)
    total_volume += volume(p);
  dMass total;
  dMassSetZero(&total);
  for (const ObjectPart& p : o.parts) {
    dMass pm;
    const double mass = o.mass * volume(p) / total_volume;
    switch (p.shape) {
      case Shape::kBox:
        dMassSetBoxTotal(&pm, mass, p.size.x(), p.size.y(), p.size.z());
        break;
      case Shape::kSphere:
        dMassSetSphereTotal(&pm, mass, p.size.x());
        break;
      case Shape::kCylinder:
        dMassSetCylinderTotal(&pm, mass, 3, p.size.x(), p.size.z());
        break;
      case Shape::kCapsule:
        dMassSetCapsuleTotal(&pm, mass, 3, p.size.x(), p.size.z());
        break;
    }
    const Eigen::Matrix3d& r = p.base_T_part.linear();
    dMatrix3 rot = {r(0, 0), r(0, 1), r(0, 2), 0,       r(1, 0), r(1, 1),
                    r(1, 2), 0,       r(2, 0), r(2, 1), r(2, 2), 0};
    dMassRotate(&pm, rot);
    const Eigen::Vector3d t = p.base_T_part.translation();
    dMassTranslate(&pm, t.x(), t.y(), t.z());
    dMassAdd(&total, &pm);
  }
  m.object_com = Eigen::Vector3d(total.c[0], total.c[1], total.c[2]);
  object_bound_ = 0.0;
  for (const ObjectPart& p : o.parts)
    object_bound_ = std::max(object_bound_, (p.base_T_part.translation() - m.object_com).norm() +
                                                part_bounding_radius(p));
  dMassTranslate(&total, -m.object_com.x(), -m.object_com.y(), -m.object_com.z());
  m.object = dBodyCreate(m.world.get());
  dBodySetMass(m.object, &total);
  const Eigen::Isometry3d world_T_body = setup.world_T_object * Eigen::Translation3d(m.object_com);
  dBodySetPosition(m.object, world_T_body.translation().x(), world_T_body.translation().y(),
                   world_T_body.translation().z());
  set_rotation(m.object, world_T_body.linear());
  m.tags.push_back({Owner::kObject, -1, -1});
  GeomTag* tag = &m.tags.back();
  for (const ObjectPart& p : o.parts) {
    dGeomID g = nullptr;
    switch (p.shape) {
      case Shape::kBox:
        g = dCreateBox(m.space.get(), p.size.x(), p.size.y(), p.size.z());
        break;
      case Shape::kSphere:
        g = dCreateSphere(m.space.get(), p.size.x());
        break;
      case Shape::kCylinder:
        g = dCreateCylinder(m.space.get(), p.size.x(), p.size.z());
        break;
      case Shape::kCapsule:
        g = dCreateCapsule(m.space.get(), p.size.x(), p.size.z());
        break;
    }
    dGeomSetBody(g, m.object);
    set_geom_offset(g, Eigen::Translation3d(-m.object_com) * p.base_T_part);
    dGeomSetData(g, tag);
    m.drawn.push_back({g, "object", o.colour});
  }
}

void OdeScene::move_palm_to(const Eigen::Isometry3d& target, int steps) noexcept {
  Impl& m = *impl_;
  steps = std::max(steps, 1);
  const Eigen::Isometry3d current = palm_pose();
  const double dt = physics_.step * steps;
  m.palm_velocity = (target.translation() - current.translation()) / dt;
  const Eigen::AngleAxisd delta(target.linear() * current.linear().transpose());
  m.palm_angular_velocity = delta.axis() * (delta.angle() / dt);
  m.palm_steps_left = steps;
  m.palm_target = target;
}

namespace {

// the palm and every finger's mount move as one rigid body
void set_palm_velocity(OdeScene::Impl& m, const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  dBodySetLinearVel(m.palm, v.x(), v.y(), v.z());
  dBodySetAngularVel(m.palm, w.x(), w.y(), w.z());
  for (dBodyID mount : m.mount) {
    if (mount == nullptr) continue;
    dBodySetLinearVel(mount, v.x(), v.y(), v.z());
    dBodySetAngularVel(mount, w.x(), w.y(), w.z());
  }
}

}  // namespace

void OdeScene::drive_palm() noexcept {
  Impl& m = *impl_;
  if (m.palm_steps_left > 0) {
    // the palm body's origin is offset from the palm frame: its velocity includes w x r
    const Eigen::Isometry3d palm = palm_pose();
    const Eigen::Vector3d r = to_eigen(dBodyGetPosition(m.palm)) - palm.translation();
    const Eigen::Vector3d v = m.palm_velocity + m.palm_angular_velocity.cross(r);
    set_palm_velocity(m, v, m.palm_angular_velocity);
    --m.palm_steps_left;
  } else {
    set_palm_velocity(m, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
}

namespace {

struct CollideContext {
  OdeScene::Impl* impl = nullptr;
  const HandModel* hand = nullptr;
  const PhysicsParams* physics = nullptr;
  StepLoad load;
  bool object_on_table = false;
};

// the count of StepLoad that a contact between these two geoms adds to
int& load_of(StepLoad& load, const GeomTag& a, const GeomTag& b) {
  const auto is = [&](Owner x, Owner y) {
    return (a.owner == x && b.owner == y) || (a.owner == y && b.owner == x);
  };
  if (is(Owner::kFinger, Owner::kObject)) return load.finger_object;
  if (is(Owner::kPalm, Owner::kObject)) return load.palm_object;
  if (is(Owner::kObject, Owner::kTable)) return load.object_table;
  return load.finger_other;
}

bool is_palm_on_object(const GeomTag& a, const GeomTag& b) {
  return (a.owner == Owner::kPalm && b.owner == Owner::kObject) ||
         (a.owner == Owner::kObject && b.owner == Owner::kPalm);
}

}  // namespace

void OdeScene::collide() noexcept {
  Impl& m = *impl_;
  dJointGroupEmpty(m.contacts.get());
  m.records.clear();
  m.palm_records.clear();
  CollideContext ctx{&m, hand_, &physics_, {}};
  for (int f = 0; f < hand_->finger_count(); ++f)
    ctx.load.fingers += mounted(f) ? 1 : 0;
  auto near = [](void* data, dGeomID a, dGeomID b) {
    auto& c = *static_cast<CollideContext*>(data);
    OdeScene::Impl& im = *c.impl;
    const auto* ta = static_cast<const GeomTag*>(dGeomGetData(a));
    const auto* tb = static_cast<const GeomTag*>(dGeomGetData(b));
    if (ta == nullptr || tb == nullptr) return;
    dBodyID ba = dGeomGetBody(a);
    dBodyID bb = dGeomGetBody(b);
    if (ba == bb) return;
    // the hand does not collide with itself within a finger or with its palm; the palm does not
    // collide with the table (a kinematic body against a static one)
    const bool hand_a = ta->owner == Owner::kPalm || ta->owner == Owner::kFinger;
    const bool hand_b = tb->owner == Owner::kPalm || tb->owner == Owner::kFinger;
    if (hand_a && hand_b) {
      if (ta->owner == Owner::kPalm || tb->owner == Owner::kPalm) return;
      if (ta->finger == tb->finger) return;
    }
    if ((ta->owner == Owner::kPalm && tb->owner == Owner::kTable) ||
        (tb->owner == Owner::kPalm && ta->owner == Owner::kTable))
      return;
    if (ba != nullptr && bb != nullptr && dAreConnected(ba, bb)) return;
    std::array<dContact, kMaxContactsPerPair> contact{};
    const int n = dCollide(a, b, kMaxContactsPerPair, &contact[0].geom, sizeof(dContact));
    if (n <= 0) return;
    auto friction_of = [&](const GeomTag* t) {
      switch (t->owner) {
        case Owner::kTable:
          return c.physics->table_friction;
        case Owner::kObject:
          return im.object_friction;
        case Owner::kFinger:
          return c.hand->finger(t->finger).friction;
        case Owner::kPalm:
          return 0.5;
      }
      return 0.5;
    };
    const double mu = std::sqrt(friction_of(ta) * friction_of(tb));
    const bool soft = hand_a || hand_b;
    if ((ta->owner == Owner::kObject && tb->owner == Owner::kTable) ||
        (tb->owner == Owner::kObject && ta->owner == Owner::kTable))
      c.object_on_table = true;
    for (int i = 0; i < n; ++i) {
      dContact& ct = contact[static_cast<std::size_t>(i)];
      ct.surface.mode = dContactApprox1;
      ct.surface.mu = mu;
      if (soft) {
        // the soft-finger contact: the skin's patch resists spinning about the normal (uniform
        // pressure on a disc of radius a: M <= (2/3) mu a N) and, by its hysteresis, rolling;
        // both limits are proportional to the normal force (Approx1). ODE counts a row for every
        // coefficient >= 0 but fills only those > 0, so an absent one is given as -1 (no row).
        const auto row = [](double coefficient) { return coefficient > 0.0 ? coefficient : -1.0; };
        ct.surface.mode |= dContactRolling | dContactAxisDep;
        ct.surface.mu2 = mu;
        ct.surface.rho = row(c.physics->finger_rolling_resistance);
        ct.surface.rho2 = ct.surface.rho;
        ct.surface.rhoN = row(2.0 / 3.0 * mu * c.physics->finger_patch_radius);
        set_softness(ct.surface, c.physics->finger_contact_stiffness,
                     c.physics->finger_contact_damping, c.physics->step);
      } else {
        set_softness(ct.surface, c.physics->rigid_contact_stiffness,
                     c.physics->rigid_contact_damping, c.physics->step);
      }
      dJointID j = dJointCreateContact(im.world.get(), im.contacts.get(), &ct);
      dJointAttach(j, ba, bb);
      ++load_of(c.load, *ta, *tb);
      // contacts on finger links feed the emulated joint torque sensors
      for (int side = 0; side < 2; ++side) {
        const GeomTag* t = side == 0 ? ta : tb;
        const GeomTag* other = side == 0 ? tb : ta;
        if (t->owner != Owner::kFinger) continue;
        if (im.records.size() >= kMaxFingerContacts) continue;
        FingerContactRecord r;
        r.finger = t->finger;
        r.link = t->link;
        r.finger_is_body1 = side == 0;
        r.with_object = other->owner == Owner::kObject;
        r.mu = mu;
        r.position = to_eigen(ct.geom.pos);
        r.link_origin = to_eigen(dBodyGetPosition(side == 0 ? ba : bb));
        // ODE's normal points into geom 1 (from b towards a)
        const Eigen::Vector3d n_ba = to_eigen(ct.geom.normal);
        r.normal = side == 0 ? -n_ba : n_ba;
        r.feedback = &im.feedback[im.records.size()];
        dJointSetFeedback(j, r.feedback);
        im.records.push_back(r);
      }
      if (is_palm_on_object(*ta, *tb) && im.palm_records.size() < kMaxFingerContacts) {
        ObjectContact pc;
        pc.point = to_eigen(ct.geom.pos);
        // ODE's normal points into geom 1 (from b towards a): into the object when it is a
        const Eigen::Vector3d n_ba = to_eigen(ct.geom.normal);
        pc.normal = (ta->owner == Owner::kObject ? n_ba : Eigen::Vector3d(-n_ba)).normalized();
        pc.friction = mu;
        pc.torsion = 2.0 / 3.0 * mu * c.physics->finger_patch_radius;
        im.palm_records.push_back(pc);
      }
    }
  };
  dSpaceCollide(m.space.get(), &ctx, near);
  load_ = ctx.load;
  object_on_table_ = ctx.object_on_table;
}

void OdeScene::measure_contacts() noexcept {
  Impl& m = *impl_;
  contact_torque_.setZero();
  for (auto& fc : finger_contacts_)
    fc = FingerContact{};
  for (const FingerContactRecord& r : m.records) {
    const Eigen::Vector3d f =
        r.finger_is_body1 ? to_eigen(r.feedback->f1) : to_eigen(r.feedback->f2);
    // ODE's torque is about the link's origin; what the force's lever does not explain there is
    // the contact's couple (spinning and rolling friction)
    const Eigen::Vector3d t =
        r.finger_is_body1 ? to_eigen(r.feedback->t1) : to_eigen(r.feedback->t2);
    const Eigen::Vector3d couple = t - (r.position - r.link_origin).cross(f);
    add_load(r.finger, r.link, r.position, f, couple);
    if (r.with_object) {
      const auto fi = static_cast<std::size_t>(r.finger);
      finger_contacts_[fi].touching = true;
      finger_contacts_[fi].off_pad = finger_contacts_[fi].off_pad || r.link < kLinksPerFinger - 1;
      finger_contacts_[fi].normal_force += std::abs(f.dot(r.normal));
    }
  }
  add_external_pushes();
}

std::vector<ObjectContact> OdeScene::object_contacts() const {
  std::vector<ObjectContact> out;
  for (const FingerContactRecord& r : impl_->records) {
    if (!r.with_object) continue;
    ObjectContact c;
    c.finger = r.finger;
    c.point = r.position;
    c.normal = r.normal.normalized();  // from the finger towards the object: into it
    c.friction = r.mu;
    c.torsion = 2.0 / 3.0 * r.mu * physics_.finger_patch_radius;
    out.push_back(c);
  }
  // the palm's, finger -1: the palm is as much a part of the grasp as a finger
  out.insert(out.end(), impl_->palm_records.begin(), impl_->palm_records.end());
  return out;
}

PhysicsStatus OdeScene::step(const FingerMatrix& tau) noexcept {
  Impl& m = *impl_;
  if (blown_up_) return PhysicsStatus::kBlowUp;
  // a non-finite torque would poison ODE's state (and trip its internal assertions)
  if (!tau.leftCols(hand_->finger_count()).allFinite()) {
    blown_up_ = true;
    return PhysicsStatus::kBlowUp;
  }
  drive_palm();
  for (int f = 0; f < hand_->finger_count(); ++f) {
    if (!mounted(f)) continue;
    const auto fi = static_cast<std::size_t>(f);
    const FingerModel& fm = hand_->finger(f);
    // actuators, with the joints' viscous friction
    const double dq0 = -dJointGetUniversalAngle1Rate(m.base_joint[fi]);
    const double dq1 = -dJointGetUniversalAngle2Rate(m.base_joint[fi]);
    const double dq2 = -dJointGetHingeAngleRate(m.medial_joint[fi]);
    const double t0 = tau(0, f) - fm.joints[0].damping * dq0;
    const double t1 = tau(1, f) - fm.joints[1].damping * dq1;
    const double t2 = tau(2, f) - fm.joints[2].damping * dq2;
    dJointAddUniversalTorques(m.base_joint[fi], -t0, -t1);
    dJointAddHingeTorque(m.medial_joint[fi], -t2);
  }
  for (int f = 0; f < hand_->finger_count(); ++f) {
    const Eigen::Vector3d& push = external_force(f);
    if (!mounted(f) || push.isZero()) continue;
    const Eigen::Vector3d tip = fingertip(f);
    dBodyAddForceAtPos(m.links[static_cast<std::size_t>(f)][2], push.x(), push.y(), push.z(),
                       tip.x(), tip.y(), tip.z());
  }
  if (m.object != nullptr && !object_force_.isZero()) {
    const Eigen::Vector3d at = object_com() + object_force_from_;
    dBodyAddForceAtPos(m.object, object_force_.x(), object_force_.y(), object_force_.z(), at.x(),
                       at.y(), at.z());
  }
  collide();
  const int messages_before = ode_messages_on_this_thread();
  dWorldStep(m.world.get(), physics_.step);
  solver_messages_ += ode_messages_on_this_thread() - messages_before;
  time_ += physics_.step;
  measure_contacts();
  if (!check_sane()) {
    blown_up_ = true;
    return PhysicsStatus::kBlowUp;
  }
  return PhysicsStatus::kOk;
}

bool OdeScene::check_sane() const noexcept {
  const Impl& m = *impl_;
  auto body_ok = [&](dBodyID b) {
    const Eigen::Vector3d p = to_eigen(dBodyGetPosition(b));
    const Eigen::Vector3d v = to_eigen(dBodyGetLinearVel(b));
    const Eigen::Vector3d w = to_eigen(dBodyGetAngularVel(b));
    return p.allFinite() && v.allFinite() && w.allFinite() && p.norm() < physics_.max_distance &&
           v.norm() < physics_.max_speed && w.norm() < 50.0 * physics_.max_speed;
  };
  if (!body_ok(m.palm)) return false;
  if (m.object != nullptr && !body_ok(m.object)) return false;
  for (int f = 0; f < hand_->finger_count(); ++f) {
    if (!mounted(f)) continue;
    const auto fi = static_cast<std::size_t>(f);
    for (dBodyID b : m.links[fi])
      if (!body_ok(b)) return false;
    // a joint torn apart: the two anchors drifted
    dVector3 a1, a2;
    dJointGetHingeAnchor(m.medial_joint[fi], a1);
    dJointGetHingeAnchor2(m.medial_joint[fi], a2);
    if ((to_eigen(a1) - to_eigen(a2)).norm() > physics_.max_joint_error) return false;
    dJointGetHingeAnchor(m.distal_joint[fi], a1);
    dJointGetHingeAnchor2(m.distal_joint[fi], a2);
    if ((to_eigen(a1) - to_eigen(a2)).norm() > physics_.max_joint_error) return false;
    dJointGetUniversalAnchor(m.base_joint[fi], a1);
    dJointGetUniversalAnchor2(m.base_joint[fi], a2);
    if ((to_eigen(a1) - to_eigen(a2)).norm() > physics_.max_joint_error) return false;
  }
  return true;
}

void OdeScene::joint_state(FingerMatrix& q, FingerMatrix& dq) const noexcept {
  const Impl& m = *impl_;
  q = q_initial_;
  dq.setZero();
  for (int f = 0; f < hand_->finger_count(); ++f) {
    if (!mounted(f)) continue;
    const auto fi = static_cast<std::size_t>(f);
    q(0, f) = -dJointGetUniversalAngle1(m.base_joint[fi]);
    q(1, f) = -dJointGetUniversalAngle2(m.base_joint[fi]);
    q(2, f) = m.medial_q(f);
    dq(0, f) = -dJointGetUniversalAngle1Rate(m.base_joint[fi]);
    dq(1, f) = -dJointGetUniversalAngle2Rate(m.base_joint[fi]);
    dq(2, f) = -dJointGetHingeAngleRate(m.medial_joint[fi]);
  }
}

double OdeScene::coupling_error(int f) const noexcept {
  if (!mounted(f)) return 0.0;
  return impl_->distal_q(f) - hand_->finger(f).distal_coupling * impl_->medial_q(f);
}

Eigen::Isometry3d OdeScene::palm_pose() const noexcept {
  const Eigen::Isometry3d body = body_pose(impl_->palm);
  return body * Eigen::Translation3d(0, 0, 0.5 * hand_->palm().size.z());
}

Eigen::Isometry3d OdeScene::link_pose(int f, int l) const noexcept {
  return body_pose(impl_->links[static_cast<std::size_t>(f)][static_cast<std::size_t>(l)]);
}

bool OdeScene::ready_this_thread() noexcept {
  try {
    ensure_ode_thread();
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

Eigen::Isometry3d OdeScene::object_pose() const noexcept {
  if (impl_->object == nullptr) return Eigen::Isometry3d::Identity();
  return body_pose(impl_->object) * Eigen::Translation3d(-impl_->object_com);
}

Eigen::Vector3d OdeScene::object_com() const noexcept {
  if (impl_->object == nullptr) return Eigen::Vector3d::Zero();
  return to_eigen(dBodyGetPosition(impl_->object));
}

Eigen::Vector3d OdeScene::object_velocity() const noexcept {
  if (impl_->object == nullptr) return Eigen::Vector3d::Zero();
  return to_eigen(dBodyGetLinearVel(impl_->object));
}

Eigen::Vector3d OdeScene::object_angular_velocity() const noexcept {
  if (impl_->object == nullptr) return Eigen::Vector3d::Zero();
  return to_eigen(dBodyGetAngularVel(impl_->object));
}

double OdeScene::height_above_object() const noexcept {
  const Impl& m = *impl_;
  if (m.object == nullptr) return std::numeric_limits<double>::infinity();
  double lowest = std::numeric_limits<double>::infinity();
  for (const Impl::Drawn& d : m.drawn) {
    // the hand's geoms: by their tag, not by the drawn name (no string compare per cycle)
    const auto* tag = static_cast<const GeomTag*>(dGeomGetData(d.geom));
    if (tag == nullptr || tag->owner == Owner::kObject) continue;
    dReal aabb[6];
    dGeomGetAABB(d.geom, aabb);
    lowest = std::min(lowest, static_cast<double>(aabb[4]));
  }
  return lowest - (object_com().z() + object_bound_);
}

SceneSnapshot OdeScene::snapshot() const {
  SceneSnapshot s;
  s.time = time_;
  s.shapes.push_back(table_shape());
  for (const Impl::Drawn& d : impl_->drawn) {
    ShapeSnapshot sh;
    sh.body = d.body;
    sh.colour = d.colour;
    sh.world_T_shape = geom_pose(d.geom);
    switch (dGeomGetClass(d.geom)) {
      case dBoxClass: {
        dVector3 len;
        dGeomBoxGetLengths(d.geom, len);
        sh.shape = Shape::kBox;
        sh.size = to_eigen(len);
        break;
      }
      case dSphereClass: {
        const double r = dGeomSphereGetRadius(d.geom);
        sh.shape = Shape::kSphere;
        sh.size = {r, r, r};
        break;
      }
      case dCylinderClass: {
        dReal r = 0, l = 0;
        dGeomCylinderGetParams(d.geom, &r, &l);
        sh.shape = Shape::kCylinder;
        sh.size = {r, r, l};
        break;
      }
      case dCapsuleClass: {
        dReal r = 0, l = 0;
        dGeomCapsuleGetParams(d.geom, &r, &l);
        sh.shape = Shape::kCapsule;
        sh.size = {r, r, l};
        break;
      }
      default:
        continue;
    }
    s.shapes.push_back(sh);
  }
  return s;
}

}  // namespace graspctl::sim
