#pragma once
//! The simulated world of one trial: a table, one object and the hand, on one physics engine.
//! The hand is built from the HandModel: each link is a capsule, the distal link carries the
//! fingertip sphere rigidly, abduction and base flexion turn about perpendicular axes through one
//! point, medial and distal flexion are hinges, all with the model's limits. The distal joint
//! follows the medial one through the tendon (distal = coupling * medial, an equality solved with
//! the other constraints), so the medial actuator carries what loads the distal link. The palm
//! follows the scripted arm pose.
//!
//! Scene is what every engine offers (ODE in sim/ode_scene.hpp, the default; MuJoCo in
//! sim/mujoco_scene.hpp where the build found it); make_scene() builds one. The scene is the
//! simulation's ground truth (contacts, the object's pose); SimBackend shows the controller only
//! what a real hand reports. docs/simulation.md maps each model element onto each engine.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "controller/hand_model.hpp"
#include "controller/hand_state.hpp"
#include "protocol/trial_types.hpp"
#include "sim/object_catalogue.hpp"

namespace graspctl::sim {

using graspctl::Engine;

//! Whether this build can run the engine (MuJoCo is an optional dependency).
bool engine_available(Engine engine) noexcept;
//! Throws ConfigError naming the engine and what the build lacks when it cannot run it.
void require_engine(Engine engine);

//! Physical parameters of the simulation that are not part of the hand or the object.
struct PhysicsParams {
  double step = 0.0005;                     //!< physics step [s]; a control cycle is several steps
  double gravity = 9.81;                    //!< [m/s^2], along -z of the world
  double table_friction = 0.5;              //!< table surface Coulomb coefficient [-]
  double finger_contact_stiffness = 3.0e4;  //!< soft fingertip skin [N/m]
  double finger_contact_damping = 30.0;     //!< [N s/m]
  //! radius of the skin's contact patch: the spinning friction of a soft-finger contact [m]
  double finger_patch_radius = 0.003;
  //! rolling resistance of the skin, as a lever arm of the normal force [m]
  double finger_rolling_resistance = 0.0002;
  //! time constant in which joints, joint stops and the tendon's gear correct a drift [s]:
  //! ODE's error reduction is step / this, so the correction does not depend on the step
  double joint_error_time = 0.0025;
  double rigid_contact_stiffness = 2.0e5;  //!< object on table [N/m]
  double rigid_contact_damping = 300.0;    //!< [N s/m]
  double max_speed = 30.0;                 //!< a body faster than this has blown up [m/s]
  double max_distance = 5.0;               //!< a body farther from the origin has blown up [m]
  double max_joint_error = 0.005;          //!< a joint torn apart by more than this blew up [m]
};

//! What a scene is built from.
struct SceneSetup {
  const HandModel* hand = nullptr;  //!< required; must outlive the scene
  //! fingers mounted on the palm (modular hand: a form's fingers), by model index; empty: all
  std::vector<int> fingers;
  Eigen::Isometry3d world_T_palm = Eigen::Isometry3d::Identity();  //!< initial palm pose
  FingerMatrix q_initial = FingerMatrix::Zero();  //!< initial actuated joint positions [rad]
  const ObjectModel* object = nullptr;            //!< optional; must outlive the scene
  //! where the object's base frame (centre of its footprint) stands on the table
  Eigen::Isometry3d world_T_object = Eigen::Isometry3d::Identity();
  double object_friction = -1.0;  //!< overrides the catalogue's friction when > 0 [-]
};

//! The simulation's ground truth about one finger's contact with the object in the last step.
struct FingerContact {
  bool touching = false;  //!< any link of the finger touches the object
  //! a link but the fingertip pad (the distal phalanx with its fingertip) touches it
  bool off_pad = false;
  double normal_force = 0.0;  //!< sum of the normal forces on the object [N]
};

//! One point where a finger touched the object in the last step, as a grasp's quality reads it.
struct ObjectContact {
  int finger = -1;                                    //!< the finger's model index; -1: the palm
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    //!< in the world [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  //!< unit, into the object
  double friction = 0.0;                              //!< the contact's Coulomb coefficient [-]
  //! the soft skin's torque about the normal per unit normal force, (2/3) mu a [m]
  double torsion = 0.0;
};

//! What the last step's constraint system held: the contact joints by the bodies they join, and
//! the rows they add. A soft contact (a finger or the palm on anything) has 6 rows: the normal,
//! two friction directions, two rolling and one spinning row; a rigid one (the object on the
//! table) has 3. Each mounted finger's joints add kJointRowsPerFinger more (a universal joint 4,
//! two hinges 5 each, the tendon's gear 1; a joint at a stop adds one row per stopped axis,
//! not counted here).
struct StepLoad {
  static constexpr int kJointRowsPerFinger = 15;
  static constexpr int kSoftContactRows = 6;
  static constexpr int kRigidContactRows = 3;
  int finger_object = 0;  //!< a finger's link or tip on the object
  int finger_other = 0;   //!< a finger on the table or on another finger
  int palm_object = 0;    //!< the palm on the object
  int object_table = 0;   //!< the object on the table
  int fingers = 0;        //!< mounted fingers
  int contacts() const noexcept {
    return finger_object + finger_other + palm_object + object_table;
  }
  int rows() const noexcept {
    return fingers * kJointRowsPerFinger +
           (finger_object + finger_other + palm_object) * kSoftContactRows +
           object_table * kRigidContactRows;
  }
};

//! A shape to draw: one primitive of a body at one moment. No ODE types, for renderers.
struct ShapeSnapshot {
  std::string body;  //!< "table", "palm", "object", "index.distal", ...
  Shape shape = Shape::kBox;
  //! Box: edge lengths; sphere: (r, r, r); cylinder and capsule: (r, r, straight length) [m]
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d world_T_shape = Eigen::Isometry3d::Identity();
  std::array<float, 4> colour{0.7F, 0.7F, 0.7F, 1.0F};  //!< RGBA in 0..1
};

//! The hand's colours in a snapshot, on every engine (RGBA in 0..1).
inline constexpr std::array<float, 4> kPalmColour{0.35F, 0.37F, 0.40F, 1.0F};
inline constexpr std::array<float, 4> kLinkColour{0.55F, 0.57F, 0.60F, 1.0F};
inline constexpr std::array<float, 4> kTipColour{0.25F, 0.25F, 0.28F, 1.0F};

//! Every shape of the scene at one moment.
struct SceneSnapshot {
  double time = 0.0;  //!< [s]
  std::vector<ShapeSnapshot> shapes;
};

//! Result of one physics step (real-time: a code, never an exception).
enum class PhysicsStatus : std::uint8_t { kOk = 0, kBlowUp = 1 };

//! The world of one trial on one engine. Not copyable; one per thread at a time (it is not
//! shared). What does not depend on the engine (the set-up's checks, the sensors' lever arms, the
//! hand's reach) is computed here from the engine's link poses.
class Scene {
 public:
  virtual ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  virtual Engine engine() const noexcept = 0;
  const HandModel& hand() const noexcept { return *hand_; }
  const PhysicsParams& physics() const noexcept { return physics_; }
  //! Whether finger f is mounted on the palm.
  bool mounted(int f) const noexcept;
  //! Simulated time [s].
  double time() const noexcept { return time_; }

  //! Sets the palm pose to reach, moving at constant velocity over the next step() calls until
  //! it is reached after steps more steps (at least 1).
  virtual void move_palm_to(const Eigen::Isometry3d& world_T_palm, int steps) noexcept = 0;
  //! An external force on finger f's fingertip centre, in the world frame [N], held until it is
  //! changed (an operator pushing the finger, as in the paper's Fig. 3 and 4). The torque sensors
  //! feel it like a contact.
  void set_external_force(int f, const Eigen::Vector3d& force) noexcept;
  //! An external force on the object, in the world frame [N], acting at a point given relative
  //! to its centre of mass in the world frame [m], held until it is changed (a pull or a bump
  //! after the hold, docs/quality.md). Zero: none.
  void set_object_force(const Eigen::Vector3d& force,
                        const Eigen::Vector3d& from_com = Eigen::Vector3d::Zero()) noexcept;
  //! One physics step with these actuator torques held on the actuated joints [Nm].
  virtual PhysicsStatus step(const FingerMatrix& tau) noexcept = 0;
  //! True once a step blew up (NaN, a body too fast or too far, a joint torn apart).
  bool blown_up() const noexcept { return blown_up_; }

  //! Actuated joint positions [rad] and velocities [rad/s]; unmounted fingers read q_initial, 0.
  virtual void joint_state(FingerMatrix& q, FingerMatrix& dq) const noexcept = 0;
  //! Torque that the contacts of the last step exerted on each actuated joint [Nm]: the contact
  //! forces on the finger's links mapped through the joint axes (the distal joint's share goes
  //! to the medial joint through the coupling ratio).
  const FingerMatrix& contact_torque() const noexcept { return contact_torque_; }
  //! Distal-joint coupling error (distal - coupling * medial) of finger f [rad].
  virtual double coupling_error(int f) const noexcept = 0;

  virtual Eigen::Isometry3d palm_pose() const noexcept = 0;
  //! Pose of link l (0 proximal, 1 medial, 2 distal) of a mounted finger f: its centre of mass,
  //! z along the link (the link frame of finger_frames() moved by com * length along z).
  virtual Eigen::Isometry3d link_pose(int f, int l) const noexcept = 0;
  //! Pose of the object's base frame (centre of its footprint) [m]; identity if there is none.
  virtual Eigen::Isometry3d object_pose() const noexcept = 0;
  //! Object's centre of mass in the world [m].
  virtual Eigen::Vector3d object_com() const noexcept = 0;
  //! Object's linear and angular velocity [m/s], [rad/s].
  virtual Eigen::Vector3d object_velocity() const noexcept = 0;
  virtual Eigen::Vector3d object_angular_velocity() const noexcept = 0;
  bool has_object() const noexcept { return has_object_; }
  //! Whether the object touches the table in the last step.
  bool object_on_table() const noexcept { return object_on_table_; }
  //! Ground truth contacts of each finger with the object in the last step.
  const std::array<FingerContact, kMaxFingers>& finger_contacts() const noexcept {
    return finger_contacts_;
  }
  //! Every point where a finger or the palm touched the object in the last step.
  virtual std::vector<ObjectContact> object_contacts() const = 0;
  //! The object's bounding radius about its centre of mass [m] (0 without object).
  double object_bound() const noexcept { return object_bound_; }
  //! Fingertip centre of finger f in the world [m].
  Eigen::Vector3d fingertip(int f) const noexcept;
  //! How far the hand stays from ever touching the object while the palm translates by
  //! palm_path (world, from where it is now) with the fingers in any posture [m]: the least, over
  //! the palm and each mounted finger, of the distance from the object's centre of mass to the
  //! path of the finger's base joint (the palm's centre), minus the finger's reach (the palm's
  //! half-diagonal) and the object's bounding radius. Positive: no joint motion and no part of
  //! that path can bring any part of the hand to the object where it is. +inf without object.
  double hand_clearance(const Eigen::Vector3d& palm_path) const noexcept;
  //! How far the lowest point of the hand (any finger link, fingertip or palm corner) is above the
  //! highest point the object can have (the top of its bounding sphere) [m]; +inf without object.
  virtual double height_above_object() const noexcept = 0;
  //! Every shape with its pose and colour (allocates: not for the control cycle).
  virtual SceneSnapshot snapshot() const = 0;

  //! Readies the engine for stepping on the calling thread (ODE keeps per-thread data; a linked
  //! hand steps on its emulator's thread); false if it could not.
  virtual bool ready_this_thread() noexcept { return true; }
  //! The engine's messages (ODE's LCP warnings, MuJoCo's warnings) raised by this scene's steps
  //! so far [-].
  int solver_messages() const noexcept { return solver_messages_; }

  //! Number of contact joints created in the last step.
  int contact_count() const noexcept { return load_.contacts(); }
  //! The contacts and rows of the last step's constraint system.
  const StepLoad& step_load() const noexcept { return load_; }

 protected:
  //! Checks the set-up and the physics (ConfigError names what is wrong) and keeps what every
  //! engine needs of them.
  Scene(const SceneSetup& setup, const PhysicsParams& physics);

  //! A force at a point and a couple (both in the world) on link l of finger f, added to its
  //! joints' loads in contact_torque_.
  void add_load(int finger, int link, const Eigen::Vector3d& position, const Eigen::Vector3d& force,
                const Eigen::Vector3d& couple) noexcept;
  //! Adds an operator's push on each fingertip (set_external_force) to contact_torque_.
  void add_external_pushes() noexcept;
  //! The force set_external_force() holds on finger f [N].
  const Eigen::Vector3d& external_force(int f) const noexcept {
    return external_force_[static_cast<std::size_t>(f)];
  }
  //! The fingers the set-up mounts, by model index, ascending.
  const std::vector<int>& mounted_fingers() const noexcept { return mounted_list_; }

  const HandModel* hand_;
  PhysicsParams physics_;
  double time_ = 0.0;
  bool blown_up_ = false;
  bool object_on_table_ = false;
  StepLoad load_;
  double object_bound_ = 0.0;  //!< the object's bounding radius about its centre of mass [m]
  FingerMatrix q_initial_ = FingerMatrix::Zero();
  FingerMatrix contact_torque_ = FingerMatrix::Zero();
  std::array<FingerContact, kMaxFingers> finger_contacts_{};
  Eigen::Vector3d object_force_ = Eigen::Vector3d::Zero();       //!< on the object [N]
  Eigen::Vector3d object_force_from_ = Eigen::Vector3d::Zero();  //!< its point from the com [m]
  int solver_messages_ = 0;

 private:
  bool has_object_ = false;
  std::array<bool, kMaxFingers> mounted_{};
  std::vector<int> mounted_list_;
  std::array<Eigen::Vector3d, kMaxFingers> external_force_{
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

//! Builds the scene on that engine; throws ConfigError if the set-up is incomplete, out of the
//! joint limits, or the engine is not in this build.
std::unique_ptr<Scene> make_scene(const SceneSetup& setup, const PhysicsParams& physics = {},
                                  Engine engine = Engine::kOde);

//! Pose of each link frame of finger f (proximal, medial, distal, fingertip centre) in the world
//! for actuated joint positions q (3) [rad], with the distal joint at coupling * medial. A link
//! frame has its origin on the link's joint and z along the link.
std::array<Eigen::Isometry3d, 4> finger_frames(const HandModel& hand, int f,
                                               const Eigen::Isometry3d& world_T_palm,
                                               const Eigen::Vector3d& q);

//! The palm's box body (behind the palm frame's xy plane) in the world.
Eigen::Isometry3d palm_body_pose(const PalmModel& palm, const Eigen::Isometry3d& world_T_palm);
//! The volume of an object part [m^3]: an object's mass is spread over its parts by volume.
double part_volume(const ObjectPart& part) noexcept;
//! The radius of the sphere about a part's centre that holds the part [m].
double part_bounding_radius(const ObjectPart& part) noexcept;
//! The table top as drawn: a thin slab under z = 0.
ShapeSnapshot table_shape();

}  // namespace graspctl::sim
