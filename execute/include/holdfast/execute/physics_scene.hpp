#pragma once
// Plain descriptions of a scene for the dynamic execution check (issue 10): one free object
// made of boxes, boxes fixed to the ground (table, L/U structures), finger pads on sliders
// pressing with a commanded force, and external wrenches (operations) on the object.
// simulate() (simulation.hpp) builds the Simbody system from these; nothing here sees Simbody.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <holdfast/model/geometry.hpp>
#include <holdfast/model/robot_model.hpp>

namespace holdfast {

struct FrictionCoefficients {
  double mu_static = 0.5;
  double mu_dynamic = 0.45;
};

/// A box fixed in some frame (the object's, the world's, a pad's).
struct PlacedBox {
  std::string name;
  Pose T_frame_box = Pose::Identity();
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< full edge lengths
};

/// The compliant contact law shared by every pair of the scene (shared/notes/simbody-contact.md).
struct ContactSettings {
  /// k in p = k d (1 + c d_dot), Pa per metre of penetration. <= 0: sized so that the object's
  /// own weight on its largest box face penetrates target_penetration_m (k = W / (A pen)).
  double stiffness_N_per_m3 = 0.0;
  /// c, s/m. <= 0: 1/sqrt(g pen) (damping ratio about 0.5 at the self-weight penetration).
  double dissipation_s_per_m = 0.0;
  double target_penetration_m = 1e-8;
  /// vt of the regularized friction; must stay <= 1e-4 m/s or resting objects creep.
  double transition_speed_mps = 1e-4;
};

/// The free object. Its frame is the Simbody body frame; boxes and COM are given in it.
struct PhysicsObject {
  std::string name = "object";
  std::vector<PlacedBox> boxes;                              ///< T_frame_box = T_object_box
  double mass_kg = 0.0;
  Eigen::Vector3d com_object_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_com_kg_m2 = Eigen::Matrix3d::Zero();  ///< about the COM, object axes
  FrictionCoefficients friction;
  Pose T_world_object = Pose::Identity();                   ///< initial pose
  Eigen::Vector3d angular_velocity_world_rad_s = Eigen::Vector3d::Zero();  ///< initial
  Eigen::Vector3d linear_velocity_world_mps = Eigen::Vector3d::Zero();     ///< initial, of the origin
};

/// A box fixed to the ground (T_frame_box = T_world_box).
struct PhysicsSupport {
  PlacedBox box;
  FrictionCoefficients friction;
};

/// A gripper body carrying finger pads (PhysicsFingerPad::gripper): a body that translates
/// freely (its orientation fixed, i.e. held rigidly by the arm), driven by
///   f = force_world_N(t) - kp x - kd x_dot + (gravity compensation of it and its pads),
/// x being its displacement (world axes) from where it starts: an arm's Cartesian impedance
/// with a force fed forward. The commanded force is what the arm pushes the grasped object with
/// through the pads, e.g. the grasp's share of a contact force distribution, which may press
/// the object against a support (an internal force a purely position-held gripper does not
/// make).
struct PhysicsGripper {
  std::string name = "gripper";
  Eigen::Vector3d centre_world_m = Eigen::Vector3d::Zero();  ///< its centre of mass at x = 0
  double mass_kg = 0.1;
  std::function<Eigen::Vector3d(double)> force_world_N;  ///< empty: 0
  double kp_N_per_m = 2e4;
  double kd_N_s_per_m = 200.0;
};

/// A finger pad: a box body on a slider along press_direction_world, driven by
///   f = force_N(t) + kp (position_m(t) - q) - kd q_dot + (gravity compensation along the axis),
/// q being the slider displacement (m) from the initial pose T_world_pad.
struct PhysicsFingerPad {
  std::string name = "pad";
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Pose T_world_pad = Pose::Identity();
  Eigen::Vector3d press_direction_world = Eigen::Vector3d::UnitX();  ///< unit
  double mass_kg = 0.05;
  FrictionCoefficients friction;
  std::function<double(double)> force_N;      ///< commanded push along the axis; empty: 0
  std::function<double(double)> position_m;   ///< slider set point for the PD term; empty: 0
  double kp_N_per_m = 0.0;
  double kd_N_s_per_m = 20.0;
  /// > 0: the drive (force + PD terms, before gravity compensation) is capped at this push,
  /// e.g. a gripper finger that cannot push harder than its force limit however far it is
  /// driven back; <= 0: no cap.
  double max_drive_force_N = 0.0;
  /// Empty: the slider's base is fixed to the ground. Set: the base is a CARRIER moving on a
  /// prescribed path, D(t) = carrier_motion_world(t) a rigid displacement of the world
  /// (D(0) = identity, so T_world_pad is the pose at t = 0): the pad's pose at slider
  /// displacement q is D(t) T_world_pad Translation(q along the axis), e.g. a fingertip that
  /// follows a planned tip path T_world_pad(t) and drags the object along a support. The
  /// carrier is rigid (an arm tracking its plan exactly): contact forces across the axis and
  /// torques go into it; only the axial component drives the slider, whose drive above acts
  /// relative to the carrier (the carrier's acceleration fed forward, so the slider moves as on
  /// a fixed base). The carrier's velocity is taken by central differences of D (1e-5 s), so D
  /// should be continuous and, for a smooth drag, C1.
  std::function<Pose(double)> carrier_motion_world;
  /// true: the pad also has contact with the supports (a fingertip dragged off the object's
  /// edge meets the table instead of falling through it); false: with the object only.
  bool touches_supports = false;
  /// > 0: k of this pad's contact with the object (Pa/m) instead of the scene's
  /// (ContactSettings::stiffness_N_per_m3, sized for the object's weight on its largest face).
  double contact_stiffness_N_per_m3 = 0.0;
  /// >= 0: the slider's base is PhysicsScene::grippers[gripper] instead of the ground (the
  /// slider and its drive then act relative to the gripper); -1: the ground (or a carrier).
  int gripper = -1;
};

/// An external wrench on the object: wrench_tool(t) in the tool frame, applied at the tool
/// frame's origin, the tool frame fixed in the object at T_object_tool (Eq. 1).
struct ExternalLoad {
  std::string name = "load";
  Pose T_object_tool = Pose::Identity();
  std::function<Wrench(double)> wrench_tool;
  /// true: wrench_tool(t) is given in WORLD axes (still about the tool origin), e.g. the
  /// effective gravity of an object carried in a moving gripper frame (plan_verify.hpp).
  bool world_axes = false;
};

/// Joint PD + gravity compensation of a simulated robot, torques saturated at the effort limits.
struct RobotControlSettings {
  double kp_revolute_Nm_per_rad = 300.0;
  double kd_revolute_Nm_s_per_rad = 30.0;
  double kp_prismatic_N_per_m = 2000.0;
  double kd_prismatic_N_s_per_m = 20.0;
  bool gravity_compensation = true;       ///< adds the model's own gravity torques at the current q
  bool saturate_at_effort_limits = true;  ///< |tau| <= effort (joints with effort 0: unlimited)
};

/// A joint driven by a commanded generalized force (N for prismatic, N m for revolute) instead
/// of its PD, e.g. a gripper finger closing with the grasp force. Gravity compensation is still
/// added; the sum is saturated at the joint's effort limit.
struct JointForceCommand {
  int q_index = -1;
  std::function<double(double)> force;  ///< of time (s)
};

/// The robot in a scene: the RobotModel's tree (pin/slider/weld, URDF masses), every movable
/// joint on PD + gravity compensation towards q_reference, and box contact between the object
/// and the box collision shapes of `contact_links` (e.g. the finger tip pads).
struct PhysicsRobot {
  const RobotModel* model = nullptr;  ///< not owned; must outlive simulate()
  Pose T_world_root = Pose::Identity();
  Eigen::VectorXd q_initial;          ///< robot.num_q() entries; starts at rest
  Eigen::VectorXd q_reference;        ///< robot.num_q() entries, held constant
  RobotControlSettings control;
  std::vector<JointForceCommand> force_commands;
  std::vector<std::string> contact_links;
  FrictionCoefficients friction;      ///< of the contact links' surfaces
};

struct PhysicsScene {
  PhysicsObject object;
  std::vector<PhysicsSupport> supports;
  std::vector<PhysicsGripper> grippers;
  std::vector<PhysicsFingerPad> pads;
  std::vector<ExternalLoad> loads;
  std::optional<PhysicsRobot> robot;
  ContactSettings contact;
  Eigen::Vector3d gravity_world_mps2 = Eigen::Vector3d(0.0, 0.0, -9.81);
};

/// Throws std::invalid_argument naming the field and value when the scene is unusable
/// (non-positive mass or sizes, no object box, a non-unit pad axis, friction out of range).
void validate_physics_scene(const PhysicsScene& scene);

/// The contact stiffness and dissipation simulate() uses for this scene (the defaults above
/// resolved).
struct ResolvedContact {
  double stiffness_N_per_m3 = 0.0;
  double dissipation_s_per_m = 0.0;
};
[[nodiscard]] ResolvedContact resolve_contact(const PhysicsScene& scene);

/// Inertia about the COM of a solid box of mass m and edge lengths size_m, in the box axes.
[[nodiscard]] Eigen::Matrix3d solid_box_inertia(double mass_kg, const Eigen::Vector3d& size_m);

}  // namespace holdfast
