#include "sim/mujoco_scene.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "controller/errors.hpp"
#include "sim/mujoco_model.hpp"

namespace graspctl::sim {
namespace {

using mjcf::geom_name;
using mjcf::joint_name;
using mjcf::kMaxContacts;
using mjcf::object_geom_name;
using mjcf::tip_name;
using mjcf::weld_time_constant;

// what a geom belongs to, for the contact pairs and the torque sensors
enum class Owner : std::uint8_t { kNone, kTable, kPalm, kFinger, kObject };

struct GeomTag {
  Owner owner = Owner::kNone;
  int finger = -1;  // model index
  int link = -1;    // 0 proximal, 1 medial, 2 distal (the tip belongs to the distal link)
};

constexpr std::array<const char*, kLinksPerFinger> kLinkNames = {"proximal", "medial", "distal"};

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};
struct VfsDeleter {
  void operator()(mjVFS* v) const noexcept {
    mj_deleteVFS(v);
    delete v;
  }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// mj_loadXML is not documented as thread-safe: scenes built in parallel take turns
std::mutex& load_mutex() {
  static std::mutex m;
  return m;
}

// the MJCF text compiled by MuJoCo from memory (never a file); ConfigError with MuJoCo's message
ModelPtr load_model(const std::string& xml) {
  // mjVFS holds 2000 file names of 1000 characters: too large for the stack
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const char* name = "graspctl_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw ConfigError("simulation: MuJoCo's virtual file system refused the generated model");
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  std::array<char, 1024> error{};
  mjModel* m = nullptr;
  {
    const std::lock_guard<std::mutex> lock(load_mutex());
    m = mj_loadXML(name, vfs.get(), error.data(), static_cast<int>(error.size()));
  }
  if (m == nullptr)
    throw ConfigError(
        fmt::format("simulation: MuJoCo refused the generated model: {}", error.data()));
  return ModelPtr(m);
}

// object i's numbers in one of MuJoCo's arrays of n numbers per object
template <class T>
T* entry(T* array, int n, int i) {
  return array + static_cast<std::ptrdiff_t>(n) * i;
}

Eigen::Vector3d vec3(const mjtNum* v) {
  return {v[0], v[1], v[2]};
}

Eigen::Isometry3d frame_of(const mjtNum* pos, const mjtNum* mat) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // MuJoCo's matrices are 3x3 row-major
  t.linear() << mat[0], mat[1], mat[2], mat[3], mat[4], mat[5], mat[6], mat[7], mat[8];
  t.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  return t;
}

// the lowest point of a geom (capsule endpoints and spheres less their radius, box corners) [m]
double lowest_point(const mjModel& m, const mjData& d, int g) {
  const Eigen::Isometry3d t = frame_of(entry(d.geom_xpos, 3, g), entry(d.geom_xmat, 9, g));
  const mjtNum* s = entry(m.geom_size, 3, g);
  switch (m.geom_type[g]) {
    case mjGEOM_SPHERE:
      return t.translation().z() - s[0];
    case mjGEOM_CAPSULE:
      return t.translation().z() - std::abs(t.linear()(2, 2)) * s[1] - s[0];
    case mjGEOM_BOX:
      return t.translation().z() - std::abs(t.linear()(2, 0)) * s[0] -
             std::abs(t.linear()(2, 1)) * s[1] - std::abs(t.linear()(2, 2)) * s[2];
    default:
      return t.translation().z();
  }
}

}  // namespace

// the MuJoCo model and data and the ids of what the scene reads back
struct MujocoScene::Impl {
  std::string mjcf;
  ModelPtr model;
  DataPtr data;

  int palm_body = -1;
  int palm_mocap = -1;  // index into mocap_pos
  std::array<std::array<int, kLinksPerFinger>, kMaxFingers> link_body{};
  // qpos and dof addresses of abduction, base flexion, medial and distal flexion
  std::array<std::array<int, kJointsPerFinger>, kMaxFingers> qpos{};
  std::array<std::array<int, kJointsPerFinger>, kMaxFingers> dof{};
  int object_body = -1;
  int object_dof = -1;
  Eigen::Vector3d object_com = Eigen::Vector3d::Zero();  // base frame -> com offset

  std::vector<GeomTag> tags;  // by geom id
  struct Drawn {
    int geom;
    std::string body;
    std::array<float, 4> colour;
  };
  std::vector<Drawn> drawn;
  std::vector<int> hand_geoms;  // palm, links and tips

  // the last step's contacts of fingers and the palm with the object (preallocated)
  std::vector<ObjectContact> object_records;

  // the scripted palm: the path it follows and its constant velocity on the way to the target
  Eigen::Isometry3d palm_path = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d palm_target = Eigen::Isometry3d::Identity();
  Eigen::Vector3d palm_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d palm_angular_velocity = Eigen::Vector3d::Zero();
  int palm_steps_left = 0;

  std::array<int, mjNWARNING> warnings_seen{};

  const mjModel& m() const { return *model; }
  const mjData& d() const { return *data; }
  Eigen::Isometry3d body_pose(int b) const {
    return frame_of(entry(data->xpos, 3, b), entry(data->xmat, 9, b));
  }
};

MujocoScene::MujocoScene(const SceneSetup& setup, const PhysicsParams& physics)
    : Scene(setup, physics), impl_(std::make_unique<Impl>()) {
  build(setup);
}

MujocoScene::~MujocoScene() = default;

const std::string& MujocoScene::mjcf() const noexcept {
  return impl_->mjcf;
}

int MujocoScene::constraint_rows() const noexcept {
  return impl_->data->nefc;
}

void MujocoScene::build(const SceneSetup& setup) {
  Impl& im = *impl_;
  im.mjcf = mjcf::write_model(setup, physics_, mounted_fingers());
  im.model = load_model(im.mjcf);
  im.data.reset(mj_makeData(im.model.get()));
  if (!im.data) throw ConfigError("simulation: MuJoCo could not allocate the scene's data");
  const mjModel* m = im.model.get();
  mjData* d = im.data.get();
  auto id = [&](mjtObj type, const std::string& name) {
    const int i = mj_name2id(m, type, name.c_str());
    if (i < 0) throw ConfigError(fmt::format("simulation: MuJoCo model lacks '{}'", name));
    return i;
  };
  im.palm_body = id(mjOBJ_BODY, "palm");
  im.palm_mocap = m->body_mocapid[id(mjOBJ_BODY, "palm.target")];
  im.tags.assign(static_cast<std::size_t>(m->ngeom), GeomTag{});
  auto tag = [&](int g, GeomTag t, std::string body, const std::array<float, 4>& colour) {
    im.tags[static_cast<std::size_t>(g)] = t;
    im.drawn.push_back({g, std::move(body), colour});
    if (t.owner != Owner::kObject) im.hand_geoms.push_back(g);
  };
  im.tags[static_cast<std::size_t>(id(mjOBJ_GEOM, "table"))] = {Owner::kTable, -1, -1};
  tag(id(mjOBJ_GEOM, "palm"), {Owner::kPalm, -1, -1}, "palm", kPalmColour);
  for (int f : mounted_fingers()) {
    const auto fi = static_cast<std::size_t>(f);
    const std::string& name = hand_->finger(f).name;
    for (int l = 0; l < kLinksPerFinger; ++l) {
      const auto li = static_cast<std::size_t>(l);
      im.link_body[fi][li] = id(mjOBJ_BODY, geom_name(f, l));
      tag(id(mjOBJ_GEOM, geom_name(f, l)), {Owner::kFinger, f, l},
          fmt::format("{}.{}", name, kLinkNames[li]), kLinkColour);
    }
    tag(id(mjOBJ_GEOM, tip_name(f)), {Owner::kFinger, f, 2}, name + ".tip", kTipColour);
    for (int j = 0; j < kJointsPerFinger; ++j) {
      const int jid = id(mjOBJ_JOINT, joint_name(f, j));
      im.qpos[fi][static_cast<std::size_t>(j)] = m->jnt_qposadr[jid];
      im.dof[fi][static_cast<std::size_t>(j)] = m->jnt_dofadr[jid];
    }
    // the initial posture, the distal joint coupled
    const Eigen::Vector3d q = q_initial_.col(f);
    for (int j = 0; j < kDofPerFinger; ++j)
      d->qpos[im.qpos[fi][static_cast<std::size_t>(j)]] = q(j);
    d->qpos[im.qpos[fi][3]] = hand_->finger(f).distal_coupling * q(2);
  }
  if (setup.object != nullptr) {
    im.object_body = id(mjOBJ_BODY, "object");
    im.object_dof = m->jnt_dofadr[id(mjOBJ_JOINT, "object.free")];
    const mjcf::MassProperties mp = mjcf::object_mass(*setup.object);
    im.object_com = mp.com;
    object_bound_ = 0.0;
    for (std::size_t k = 0; k < setup.object->parts.size(); ++k) {
      const ObjectPart& p = setup.object->parts[k];
      object_bound_ = std::max(
          object_bound_, (p.base_T_part.translation() - mp.com).norm() + part_bounding_radius(p));
      tag(id(mjOBJ_GEOM, object_geom_name(k)), {Owner::kObject, -1, -1}, "object",
          setup.object->colour);
    }
  }
  im.object_records.reserve(kMaxContacts);
  im.palm_path = setup.world_T_palm;
  im.palm_target = setup.world_T_palm;
  mj_forward(m, d);
  for (int w = 0; w < mjNWARNING; ++w)
    im.warnings_seen[static_cast<std::size_t>(w)] = d->warning[w].number;
}

void MujocoScene::move_palm_to(const Eigen::Isometry3d& target, int steps) noexcept {
  Impl& im = *impl_;
  steps = std::max(steps, 1);
  // from where the script has the palm now (the palm itself follows within a step)
  const Eigen::Isometry3d& current = im.palm_path;
  const double dt = physics_.step * steps;
  im.palm_velocity = (target.translation() - current.translation()) / dt;
  const Eigen::AngleAxisd delta(target.linear() * current.linear().transpose());
  im.palm_angular_velocity = delta.axis() * (delta.angle() / dt);
  im.palm_steps_left = steps;
  im.palm_target = target;
}

// Moves the mocap target for this step. MuJoCo gives a mocap body no velocity, so the weld's
// damping (b) would act on the palm's whole velocity v and hold it back by (b/k) v behind its
// spring (k) while the arm moves; leading the target by that much makes the damping act on the
// velocity relative to the path. With the weld's time constant tc and damping ratio 1,
// b/k = 2 tc (MuJoCo's reference acceleration -b v - k r).
void MujocoScene::drive_palm() noexcept {
  Impl& im = *impl_;
  const PalmModel& pm = hand_->palm();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  const Eigen::Isometry3d start = palm_body_pose(pm, im.palm_path);
  // the body's offset from the palm frame, for the w x r of its velocity
  const Eigen::Vector3d r = start.translation() - im.palm_path.translation();
  if (im.palm_steps_left > 0) {
    v = im.palm_velocity;
    w = im.palm_angular_velocity;
    const double h = physics_.step;
    im.palm_path.translation() += v * h;
    if (w.norm() > 0.0)
      im.palm_path.linear() =
          (Eigen::AngleAxisd(w.norm() * h, w.normalized()) * im.palm_path.linear()).eval();
    if (--im.palm_steps_left == 0) im.palm_path = im.palm_target;
  }
  const Eigen::Vector3d v_body = v + w.cross(r);
  const double lead = 2.0 * weld_time_constant(physics_);
  const Eigen::Vector3d p = start.translation() + lead * v_body;
  Eigen::Quaterniond q(start.linear());
  if (w.norm() > 0.0) q = Eigen::AngleAxisd(lead * w.norm(), w.normalized()) * q;
  mjData* d = im.data.get();
  mjtNum* pos = entry(d->mocap_pos, 3, im.palm_mocap);
  mjtNum* quat = entry(d->mocap_quat, 4, im.palm_mocap);
  for (int k = 0; k < 3; ++k)
    pos[k] = p(k);
  quat[0] = q.w();
  quat[1] = q.x();
  quat[2] = q.y();
  quat[3] = q.z();
}

// the actuators with the joints' viscous friction (as in ODE, a torque from the velocity at the
// start of the step), the operator's pushes on the fingertips and the force on the object
void MujocoScene::apply_forces(const FingerMatrix& tau) noexcept {
  Impl& im = *impl_;
  const mjModel* m = im.model.get();
  mjData* d = im.data.get();
  mju_zero(d->qfrc_applied, m->nv);
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  for (int f : mounted_fingers()) {
    const auto fi = static_cast<std::size_t>(f);
    const FingerModel& fm = hand_->finger(f);
    for (int j = 0; j < kDofPerFinger; ++j) {
      const int dof = im.dof[fi][static_cast<std::size_t>(j)];
      d->qfrc_applied[dof] =
          tau(j, f) - fm.joints[static_cast<std::size_t>(j)].damping * d->qvel[dof];
    }
  }
  // a force at a point: MuJoCo's xfrc_applied acts at the body's centre of mass
  auto push = [&](int body, const Eigen::Vector3d& force, const Eigen::Vector3d& at) {
    const Eigen::Vector3d torque = (at - vec3(entry(d->xipos, 3, body))).cross(force);
    mjtNum* applied = entry(d->xfrc_applied, 6, body);
    for (int k = 0; k < 3; ++k) {
      applied[k] += force(k);
      applied[3 + k] += torque(k);
    }
  };
  for (int f : mounted_fingers()) {
    const Eigen::Vector3d& force = external_force(f);
    if (!force.isZero()) push(im.link_body[static_cast<std::size_t>(f)][2], force, fingertip(f));
  }
  if (im.object_body >= 0 && !object_force_.isZero())
    push(im.object_body, object_force_, object_com() + object_force_from_);
}

PhysicsStatus MujocoScene::step(const FingerMatrix& tau) noexcept {
  Impl& im = *impl_;
  if (blown_up_) return PhysicsStatus::kBlowUp;
  // a non-finite input would reach MuJoCo's state (which then resets itself)
  if (!tau.leftCols(hand_->finger_count()).allFinite() || !object_force_.allFinite() ||
      !object_force_from_.allFinite()) {
    blown_up_ = true;
    return PhysicsStatus::kBlowUp;
  }
  for (int f : mounted_fingers())
    if (!external_force(f).allFinite()) {
      blown_up_ = true;
      return PhysicsStatus::kBlowUp;
    }
  drive_palm();
  apply_forces(tau);
  const mjModel* m = im.model.get();
  mjData* d = im.data.get();
  mj_step(m, d);
  time_ += physics_.step;
  // mj_step leaves the poses of the step's start: bring them (and the velocities) to its end
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  const bool warnings_ok = read_warnings();
  measure_contacts();
  if (!warnings_ok || !check_sane()) {
    blown_up_ = true;
    return PhysicsStatus::kBlowUp;
  }
  return PhysicsStatus::kOk;
}

// counts the step's new MuJoCo warnings; false if one says the state went bad (MuJoCo then
// resets its data, which also shows as a warning count that went down)
bool MujocoScene::read_warnings() noexcept {
  Impl& im = *impl_;
  const mjData* d = im.data.get();
  bool ok = true;
  for (int w = 0; w < mjNWARNING; ++w) {
    int& seen = im.warnings_seen[static_cast<std::size_t>(w)];
    const int now = d->warning[w].number;
    if (now < seen) {
      ok = false;
      solver_messages_ += 1;
    } else {
      solver_messages_ += now - seen;
      if (now > seen && (w == mjWARN_BADQPOS || w == mjWARN_BADQVEL || w == mjWARN_BADQACC))
        ok = false;
    }
    seen = now;
  }
  return ok;
}

namespace {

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

Eigen::Vector3d row(const mjtNum* frame, int i) {
  return vec3(entry(frame, 3, i));
}

}  // namespace

// Every contact of the step on a finger link loads the finger's torque sensors. MuJoCo's contact
// frame has the normal from geom1 to geom2 in its first row; the force and couple that
// mj_contactForce gives in that frame (normal, two frictions, then spin and two rolls) act on
// geom2, their opposites on geom1.
void MujocoScene::measure_contacts() noexcept {
  Impl& im = *impl_;
  const mjModel* m = im.model.get();
  const mjData* d = im.data.get();
  contact_torque_.setZero();
  for (auto& fc : finger_contacts_)
    fc = FingerContact{};
  im.object_records.clear();
  StepLoad load;
  load.fingers = static_cast<int>(mounted_fingers().size());
  bool on_table = false;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.exclude != 0 || c.efc_address < 0) continue;
    const GeomTag& a = im.tags[static_cast<std::size_t>(c.geom1)];
    const GeomTag& b = im.tags[static_cast<std::size_t>(c.geom2)];
    ++load_of(load, a, b);
    if ((a.owner == Owner::kObject && b.owner == Owner::kTable) ||
        (a.owner == Owner::kTable && b.owner == Owner::kObject))
      on_table = true;
    std::array<mjtNum, 6> w{};
    mj_contactForce(m, d, i, w.data());
    const Eigen::Vector3d n = row(c.frame, 0);
    const Eigen::Vector3d force = w[0] * n + w[1] * row(c.frame, 1) + w[2] * row(c.frame, 2);
    const Eigen::Vector3d couple = w[3] * n + w[4] * row(c.frame, 1) + w[5] * row(c.frame, 2);
    const Eigen::Vector3d at(c.pos[0], c.pos[1], c.pos[2]);
    const bool with_object = a.owner == Owner::kObject || b.owner == Owner::kObject;
    for (int side = 0; side < 2; ++side) {
      const GeomTag& t = side == 0 ? a : b;
      if (t.owner != Owner::kFinger && t.owner != Owner::kPalm) continue;
      // geom1 feels the opposite of what geom2 feels
      const double sign = side == 0 ? -1.0 : 1.0;
      if (t.owner == Owner::kFinger) add_load(t.finger, t.link, at, sign * force, sign * couple);
      if (!with_object) continue;
      if (t.owner == Owner::kFinger) {
        auto& fc = finger_contacts_[static_cast<std::size_t>(t.finger)];
        fc.touching = true;
        fc.off_pad = fc.off_pad || t.link < kLinksPerFinger - 1;
        fc.normal_force += std::abs(w[0]);
      }
      if (im.object_records.size() >= im.object_records.capacity()) continue;
      ObjectContact oc;
      oc.finger = t.owner == Owner::kFinger ? t.finger : -1;
      oc.point = at;
      // from the hand's geom towards the object's: into the object
      oc.normal = (-sign * n).normalized();
      oc.friction = c.friction[0];
      oc.torsion = 2.0 / 3.0 * c.friction[0] * physics_.finger_patch_radius;
      im.object_records.push_back(oc);
    }
  }
  add_external_pushes();
  load_ = load;
  object_on_table_ = on_table;
}

bool MujocoScene::check_sane() const noexcept {
  const Impl& im = *impl_;
  const mjModel* m = im.model.get();
  const mjData* d = im.data.get();
  for (int i = 0; i < m->nq; ++i)
    if (!std::isfinite(d->qpos[i])) return false;
  for (int i = 0; i < m->nv; ++i)
    if (!std::isfinite(d->qvel[i])) return false;
  // every moving body (the world and the mocap target have no joint)
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_jntnum[b] == 0 && m->body_mocapid[b] >= 0) continue;
    std::array<mjtNum, 6> v{};
    mj_objectVelocity(m, d, mjOBJ_BODY, b, v.data(), 0);
    const Eigen::Vector3d w(v[0], v[1], v[2]);
    const Eigen::Vector3d lin(v[3], v[4], v[5]);
    const Eigen::Vector3d p = vec3(entry(d->xpos, 3, b));
    if (!(p.norm() < physics_.max_distance && lin.norm() < physics_.max_speed &&
          w.norm() < 50.0 * physics_.max_speed))
      return false;
  }
  // the palm torn from its path (the weld is the one joint that can come apart)
  const Eigen::Vector3d path = palm_body_pose(hand_->palm(), im.palm_path).translation();
  return (im.body_pose(im.palm_body).translation() - path).norm() <= physics_.max_joint_error;
}

void MujocoScene::joint_state(FingerMatrix& q, FingerMatrix& dq) const noexcept {
  const Impl& im = *impl_;
  q = q_initial_;
  dq.setZero();
  for (int f : mounted_fingers()) {
    const auto fi = static_cast<std::size_t>(f);
    for (int j = 0; j < kDofPerFinger; ++j) {
      q(j, f) = im.data->qpos[im.qpos[fi][static_cast<std::size_t>(j)]];
      dq(j, f) = im.data->qvel[im.dof[fi][static_cast<std::size_t>(j)]];
    }
  }
}

double MujocoScene::coupling_error(int f) const noexcept {
  if (!mounted(f)) return 0.0;
  const Impl& im = *impl_;
  const auto fi = static_cast<std::size_t>(f);
  return im.data->qpos[im.qpos[fi][3]] -
         hand_->finger(f).distal_coupling * im.data->qpos[im.qpos[fi][2]];
}

Eigen::Isometry3d MujocoScene::palm_pose() const noexcept {
  return impl_->body_pose(impl_->palm_body) *
         Eigen::Translation3d(0, 0, 0.5 * hand_->palm().size.z());
}

Eigen::Isometry3d MujocoScene::link_pose(int f, int l) const noexcept {
  if (!mounted(f) || l < 0 || l >= kLinksPerFinger) return Eigen::Isometry3d::Identity();
  return impl_->body_pose(
      impl_->link_body[static_cast<std::size_t>(f)][static_cast<std::size_t>(l)]);
}

Eigen::Isometry3d MujocoScene::object_pose() const noexcept {
  if (impl_->object_body < 0) return Eigen::Isometry3d::Identity();
  return impl_->body_pose(impl_->object_body) * Eigen::Translation3d(-impl_->object_com);
}

Eigen::Vector3d MujocoScene::object_com() const noexcept {
  if (impl_->object_body < 0) return Eigen::Vector3d::Zero();
  return impl_->body_pose(impl_->object_body).translation();
}

Eigen::Vector3d MujocoScene::object_velocity() const noexcept {
  const Impl& im = *impl_;
  if (im.object_body < 0) return Eigen::Vector3d::Zero();
  // a free joint's linear velocity is its body origin's (the com) in the world
  const mjtNum* v = im.data->qvel + im.object_dof;
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d MujocoScene::object_angular_velocity() const noexcept {
  const Impl& im = *impl_;
  if (im.object_body < 0) return Eigen::Vector3d::Zero();
  // a free joint's angular velocity is in its body's frame
  const mjtNum* v = im.data->qvel + im.object_dof + 3;
  return im.body_pose(im.object_body).linear() * Eigen::Vector3d(v[0], v[1], v[2]);
}

std::vector<ObjectContact> MujocoScene::object_contacts() const {
  return impl_->object_records;
}

double MujocoScene::height_above_object() const noexcept {
  const Impl& im = *impl_;
  if (im.object_body < 0) return std::numeric_limits<double>::infinity();
  double lowest = std::numeric_limits<double>::infinity();
  for (int g : im.hand_geoms)
    lowest = std::min(lowest, lowest_point(im.m(), im.d(), g));
  return lowest - (object_com().z() + object_bound_);
}

SceneSnapshot MujocoScene::snapshot() const {
  const Impl& im = *impl_;
  SceneSnapshot s;
  s.time = time_;
  s.shapes.push_back(table_shape());
  for (const Impl::Drawn& dr : im.drawn) {
    ShapeSnapshot sh;
    sh.body = dr.body;
    sh.colour = dr.colour;
    sh.world_T_shape =
        frame_of(entry(im.d().geom_xpos, 3, dr.geom), entry(im.d().geom_xmat, 9, dr.geom));
    const mjtNum* size = entry(im.m().geom_size, 3, dr.geom);
    switch (im.m().geom_type[dr.geom]) {
      case mjGEOM_BOX:
        sh.shape = Shape::kBox;
        sh.size = 2.0 * Eigen::Vector3d(size[0], size[1], size[2]);
        break;
      case mjGEOM_SPHERE:
        sh.shape = Shape::kSphere;
        sh.size = Eigen::Vector3d::Constant(size[0]);
        break;
      case mjGEOM_CYLINDER:
        sh.shape = Shape::kCylinder;
        sh.size = {size[0], size[0], 2.0 * size[1]};
        break;
      case mjGEOM_CAPSULE:
        sh.shape = Shape::kCapsule;
        sh.size = {size[0], size[0], 2.0 * size[1]};
        break;
      default:
        continue;
    }
    s.shapes.push_back(sh);
  }
  return s;
}

}  // namespace graspctl::sim
