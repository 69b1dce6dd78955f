#pragma once
// The robot as an immutable kinematic tree, loaded from a URDF (through urdfdom, privately).
//
// Indexing (stable for a given URDF):
//  * Links are stored in depth-first pre-order from the root link (index 0); a link's children
//    are visited in the order of their joints' names. Every parent precedes its children, so a
//    single forward pass over the links computes forward kinematics.
//  * Joint j connects parent_link -> child_link, and child_link == j + 1 (every link but the
//    root has exactly one parent joint). Joints are thus ordered like their child links.
//  * Configuration vector q: one entry per movable (revolute, continuous, prismatic) joint, in
//    increasing joint index; Joint::q_index gives the entry (-1 for fixed joints). Mimic joints
//    keep their own entry (see Joint::mimic and apply_mimic_joints()).
//
// Units: m, rad, kg, kg·m², N, N·m, m/s, rad/s. Poses follow geometry.hpp's T_a_b rule.
// A RobotModel is const after loading and safe to share between threads.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/geometry.hpp"

namespace holdfast {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

/// "revolute", "continuous", "prismatic" or "fixed".
const char* to_string(JointType type);

/// Mass properties of a link. The inertia is about the COM, with axes parallel to the link frame
/// (a URDF inertial rpy is folded in: I_link = R I_urdf R^T).
struct Inertial {
  double mass_kg = 0.0;
  Eigen::Vector3d com_link_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_com_kgm2 = Eigen::Matrix3d::Zero();
};

struct Link {
  std::string name;
  int parent_joint = -1;              ///< -1 for the root link
  int parent_link = -1;               ///< -1 for the root link
  std::vector<int> child_joints;      ///< joints whose parent is this link
  /// Index of the topmost link rigidly attached to this one through fixed joints only (itself if
  /// its parent joint is movable or it is the root). Links with equal rigid_body move together.
  int rigid_body = 0;
  bool has_inertial = false;          ///< false: no <inertial> in the URDF (mass 0)
  Inertial inertial;
  /// Collision geometry in the link frame (URDF <collision>: box, cylinder, sphere). Meshes are
  /// skipped and listed in RobotModel::warnings().
  std::vector<PlacedShape> collision_shapes;
};

struct JointLimits {
  double lower = 0.0;        ///< rad or m; -inf for continuous joints
  double upper = 0.0;        ///< rad or m; +inf for continuous joints
  double velocity = 0.0;     ///< rad/s or m/s (0 when the URDF gives none)
  double effort = 0.0;       ///< N·m or N (0 when the URDF gives none)
};

/// q[joint] = multiplier * q[mimicked_joint] + offset (URDF <mimic>).
struct MimicJoint {
  int mimicked_joint = -1;
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  /// Pose of the joint frame (= child link frame at q = 0) in the parent link frame.
  Pose T_parent_joint = Pose::Identity();
  /// Unit axis in the joint frame (rotation axis or translation direction).
  Eigen::Vector3d axis_joint = Eigen::Vector3d::UnitZ();
  JointLimits limits;
  int q_index = -1;                   ///< entry in q; -1 for fixed joints
  std::optional<MimicJoint> mimic;

  bool movable() const { return type != JointType::kFixed; }
};

/// One 7-DOF arm found by the Baxter naming convention: joints <side>_s0, _s1, _e0, _e1, _w0,
/// _w1, _w2. The path from the root link to the tip link has exactly these seven movable joints;
/// the fixed transforms between them are precomputed for the fast per-arm kinematics.
struct ArmChain {
  static constexpr int kDof = 7;
  std::string name;                   ///< "left" or "right"
  std::array<int, kDof> joints{};     ///< joint indices, s0..w2
  std::array<int, kDof> q_indices{};  ///< their entries in the full q
  int hand_link = -1;                 ///< <side>_hand
  /// The IK/end-effector frame: <side>_gripper if the URDF has it, else <side>_hand.
  int tip_link = -1;
  /// Prismatic finger joints under the hand (e.g. l_gripper_l_finger_joint), possibly empty.
  std::vector<int> finger_joints;

  // Precomputed for the fast path (kinematics.hpp): T_root_tip(q) =
  //   T_pre[0] M0(q0) T_pre[1] M1(q1) ... T_pre[6] M6(q6) T_post, Mi a rotation about axis[i].
  std::array<Pose, kDof> T_pre;
  std::array<Eigen::Vector3d, kDof> axis;
  Pose T_post = Pose::Identity();
  // The same product with every joint axis turned onto its frame's z (kinematics.cpp's fast
  // path): T_root_tip(q) = Z_pre[0] Rz(q0) Z_pre[1] Rz(q1) ... Z_pre[6] Rz(q6) Z_post, where
  // Z_pre[i] = A[i-1]^T T_pre[i] A[i], Z_post = A[6]^T T_post, A[i] z = axis[i] (A[-1] = I).
  std::array<Pose, kDof> Z_pre;
  Pose Z_post = Pose::Identity();
  Eigen::Matrix<double, kDof, 1> lower;   ///< joint limits of the seven joints
  Eigen::Matrix<double, kDof, 1> upper;
  /// The "neutral" arm configuration of the Baxter SDK (facts section 9, S5 limb.py):
  /// [0, -0.55, 0, 0.75, 0, 1.26, 0] rad, clamped into this chain's limits.
  Eigen::Matrix<double, kDof, 1> neutral;
};

class RobotModel {
 public:
  /// Built by load_urdf_file / load_urdf_string; a default-constructed model is empty.
  RobotModel() = default;

  const std::string& name() const { return name_; }
  /// The file (or the name given for messages) the model was loaded from.
  const std::string& source() const { return source_; }

  int num_links() const { return static_cast<int>(links_.size()); }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  /// Size of q: the number of movable joints.
  int num_q() const { return static_cast<int>(q_joints_.size()); }

  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  /// Link / joint by index; throws std::out_of_range on a bad index.
  const Link& link(int index) const { return links_.at(static_cast<std::size_t>(index)); }
  const Joint& joint(int index) const { return joints_.at(static_cast<std::size_t>(index)); }
  /// Joint index of q entry i.
  int joint_of_q(int q_index) const { return q_joints_.at(static_cast<std::size_t>(q_index)); }

  std::optional<int> find_link(const std::string& name) const;
  std::optional<int> find_joint(const std::string& name) const;
  /// As find_*, but throws InputError(source(), key, "unknown link 'NAME'...") when missing;
  /// `key` names where the user gave the name (e.g. "--link" or "scene.robot.tip").
  int link_index(const std::string& name, const std::string& key = "link") const;
  int joint_index(const std::string& name, const std::string& key = "joint") const;

  /// q with every movable joint at zero, clamped into its limits (a joint whose range excludes
  /// 0 sits at its nearer limit).
  Eigen::VectorXd zero_configuration() const;
  /// Lower / upper position limits of q (±inf for continuous joints).
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;

  /// The arms found by the Baxter convention ("left", "right"), in that order, possibly empty.
  const std::vector<ArmChain>& arms() const { return arms_; }
  /// The named arm; throws InputError(source(), key, ...) listing the arms present if missing.
  const ArmChain& arm(const std::string& side, const std::string& key = "arm") const;

  /// Things loading skipped (mesh collision geometry, ...), one line each, reported once here.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  friend class RobotModelBuilder;
  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> q_joints_;
  std::vector<ArmChain> arms_;
  std::vector<std::string> warnings_;
};

/// Sets every mimic joint's entry of q from its mimicked joint (q must have num_q() entries).
void apply_mimic_joints(const RobotModel& model, Eigen::VectorXd& q);

/// Loads a URDF file. Throws InputError naming the file on an unreadable or malformed URDF.
[[nodiscard]] RobotModel load_urdf_file(const std::string& path);
/// Loads URDF XML text; `name_for_messages` stands for the file in errors and source().
[[nodiscard]] RobotModel load_urdf_string(const std::string& xml,
                                          const std::string& name_for_messages);

}  // namespace holdfast
