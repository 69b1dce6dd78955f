// RobotModel: loading a URDF through urdfdom into the project's own kinematic tree.

#include "holdfast/model/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <urdf_parser/urdf_parser.h>

#include "holdfast/model/input_error.hpp"

namespace holdfast {

const char* to_string(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFixed: return "fixed";
  }
  return "unknown";
}

// Fills a RobotModel from urdfdom's tree; the only place that sees urdfdom types.
class RobotModelBuilder {
 public:
  RobotModelBuilder(const urdf::ModelInterface& urdf, std::string source)
      : urdf_(urdf), source_(std::move(source)) {}

  RobotModel build() {
    model_.name_ = urdf_.getName();
    model_.source_ = source_;
    const urdf::LinkConstSharedPtr root = urdf_.getRoot();
    if (!root) throw InputError(source_, "robot", "the URDF has no root link");
    add_link_recursive(*root, -1, -1);
    for (Joint& joint : model_.joints_) {
      if (!joint.movable()) continue;
      joint.q_index = static_cast<int>(model_.q_joints_.size());
      model_.q_joints_.push_back(static_cast<int>(&joint - model_.joints_.data()));
    }
    resolve_mimics();
    find_arms();
    return std::move(model_);
  }

 private:
  static Pose to_pose(const urdf::Pose& p) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                     .normalized()
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    return T;
  }

  void add_link_recursive(const urdf::Link& ulink, int parent_link, int parent_joint) {
    const int index = static_cast<int>(model_.links_.size());
    Link link;
    link.name = ulink.name;
    link.parent_link = parent_link;
    link.parent_joint = parent_joint;
    read_inertial(ulink, link);
    read_collisions(ulink, link);
    if (parent_joint < 0 || model_.joints_[static_cast<std::size_t>(parent_joint)].movable()) {
      link.rigid_body = index;
    } else {
      link.rigid_body = model_.links_[static_cast<std::size_t>(parent_link)].rigid_body;
    }
    model_.links_.push_back(std::move(link));

    // Children in the order of their joints' names (documented in robot_model.hpp).
    std::vector<urdf::JointSharedPtr> children = ulink.child_joints;
    std::sort(children.begin(), children.end(),
              [](const urdf::JointSharedPtr& a, const urdf::JointSharedPtr& b) {
                return a->name < b->name;
              });
    for (const urdf::JointSharedPtr& ujoint : children) {
      const urdf::LinkConstSharedPtr child = urdf_.getLink(ujoint->child_link_name);
      if (!child) {
        throw InputError(source_, "joint '" + ujoint->name + "'",
                         "child link '" + ujoint->child_link_name + "' does not exist");
      }
      const int joint_index = static_cast<int>(model_.joints_.size());
      model_.joints_.push_back(read_joint(*ujoint, index));
      // Pre-order: the child link is pushed next, so its index is joint_index + 1.
      model_.joints_.back().child_link = joint_index + 1;
      model_.links_[static_cast<std::size_t>(index)].child_joints.push_back(joint_index);
      add_link_recursive(*child, index, joint_index);
    }
  }

  void read_inertial(const urdf::Link& ulink, Link& link) {
    if (!ulink.inertial) return;
    const urdf::Inertial& in = *ulink.inertial;
    if (!(in.mass >= 0.0) || !std::isfinite(in.mass)) {
      throw InputError(source_, "link '" + ulink.name + "'.inertial.mass",
                       "mass " + std::to_string(in.mass) + " is not a finite value >= 0");
    }
    link.has_inertial = true;
    const Pose T_link_inertial = to_pose(in.origin);
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    link.inertial.mass_kg = in.mass;
    link.inertial.com_link_m = T_link_inertial.translation();
    link.inertial.inertia_com_kgm2 = T_link_inertial.linear() * I * T_link_inertial.linear().transpose();
  }

  void read_collisions(const urdf::Link& ulink, Link& link) {
    int count = 0;
    for (const urdf::CollisionSharedPtr& c : ulink.collision_array) {
      ++count;
      if (!c || !c->geometry) continue;
      PlacedShape placed;
      placed.name = c->name.empty() ? ulink.name + "/collision" + std::to_string(count) : c->name;
      placed.T_parent_shape = to_pose(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(*c->geometry);
          placed.shape = BoxShape{Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z)};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
          placed.shape = CylinderShape{cyl.radius, cyl.length};
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& sphere = static_cast<const urdf::Sphere&>(*c->geometry);
          placed.shape = SphereShape{sphere.radius};
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(*c->geometry);
          model_.warnings_.push_back("link '" + ulink.name + "': mesh collision geometry '" +
                                     mesh.filename +
                                     "' skipped (holdfast uses box, cylinder and sphere only)");
          continue;
        }
      }
      link.collision_shapes.push_back(std::move(placed));
    }
  }

  Joint read_joint(const urdf::Joint& uj, int parent_link) {
    Joint joint;
    joint.name = uj.name;
    joint.parent_link = parent_link;
    joint.T_parent_joint = to_pose(uj.parent_to_joint_origin_transform);
    const std::string key = "joint '" + uj.name + "'";
    switch (uj.type) {
      case urdf::Joint::REVOLUTE: joint.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: joint.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: joint.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: joint.type = JointType::kFixed; break;
      default:
        throw InputError(source_, key + ".type",
                         "unsupported joint type (expected revolute, continuous, prismatic or "
                         "fixed)");
    }
    if (joint.movable()) {
      Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
      if (!(axis.norm() > 1e-12)) {
        throw InputError(source_, key + ".axis", "the axis is zero");
      }
      joint.axis_joint = axis.normalized();
    }
    if (uj.limits) {
      joint.limits.lower = uj.limits->lower;
      joint.limits.upper = uj.limits->upper;
      joint.limits.velocity = uj.limits->velocity;
      joint.limits.effort = uj.limits->effort;
    }
    if (joint.type == JointType::kContinuous) {
      joint.limits.lower = -std::numeric_limits<double>::infinity();
      joint.limits.upper = std::numeric_limits<double>::infinity();
    }
    if (joint.movable() && !(joint.limits.lower <= joint.limits.upper)) {
      std::ostringstream msg;
      msg << "lower limit " << joint.limits.lower << " is above upper limit "
          << joint.limits.upper;
      throw InputError(source_, key + ".limit", msg.str());
    }
    if (uj.mimic && joint.movable()) {
      MimicJoint mimic;
      mimic.multiplier = uj.mimic->multiplier;
      mimic.offset = uj.mimic->offset;
      joint.mimic = mimic;
      mimic_names_.emplace_back(model_.joints_.size(), uj.mimic->joint_name);
    }
    return joint;
  }

  void resolve_mimics() {
    for (const auto& [joint_index, target_name] : mimic_names_) {
      Joint& joint = model_.joints_[joint_index];
      const std::optional<int> target = model_.find_joint(target_name);
      if (!target || !model_.joints_[static_cast<std::size_t>(*target)].movable()) {
        throw InputError(source_, "joint '" + joint.name + "'.mimic",
                         "mimicked joint '" + target_name + "' is not a movable joint");
      }
      joint.mimic->mimicked_joint = *target;
    }
  }

  // The Baxter convention: <side>_s0 ... <side>_w2, tip <side>_gripper or <side>_hand.
  void find_arms() {
    static const char* const kSuffixes[ArmChain::kDof] = {"_s0", "_s1", "_e0", "_e1",
                                                          "_w0", "_w1", "_w2"};
    for (const std::string side : {"left", "right"}) {
      ArmChain arm;
      arm.name = side;
      int found = 0;
      std::string missing;
      for (int i = 0; i < ArmChain::kDof; ++i) {
        const std::optional<int> j = model_.find_joint(side + kSuffixes[i]);
        if (j) {
          arm.joints[static_cast<std::size_t>(i)] = *j;
          ++found;
        } else {
          missing += (missing.empty() ? "" : ", ") + side + kSuffixes[i];
        }
      }
      if (found == 0) continue;
      if (found < ArmChain::kDof) {
        model_.warnings_.push_back("arm '" + side + "' not built: missing joints " + missing);
        continue;
      }
      const std::optional<int> hand = model_.find_link(side + "_hand");
      const std::optional<int> gripper = model_.find_link(side + "_gripper");
      const int w2_child = model_.joints_[static_cast<std::size_t>(arm.joints[6])].child_link;
      arm.hand_link = hand ? *hand : w2_child;
      arm.tip_link = gripper ? *gripper : arm.hand_link;
      std::string problem = build_chain(arm);
      if (!problem.empty()) {
        model_.warnings_.push_back("arm '" + side + "' not built: " + problem);
        continue;
      }
      collect_fingers(arm.hand_link, arm);
      model_.arms_.push_back(std::move(arm));
    }
  }

  // Precomputes T_pre/axis/T_post; returns a description of what is wrong, empty if fine.
  std::string build_chain(ArmChain& arm) {
    std::vector<int> path;  // joints from the root to the tip
    for (int link = arm.tip_link; model_.links_[static_cast<std::size_t>(link)].parent_joint >= 0;
         link = model_.links_[static_cast<std::size_t>(link)].parent_link) {
      path.push_back(model_.links_[static_cast<std::size_t>(link)].parent_joint);
    }
    std::reverse(path.begin(), path.end());
    Pose T = Pose::Identity();
    int next = 0;
    for (int j : path) {
      const Joint& joint = model_.joints_[static_cast<std::size_t>(j)];
      T = T * joint.T_parent_joint;
      if (!joint.movable()) continue;
      if (next >= ArmChain::kDof || arm.joints[static_cast<std::size_t>(next)] != j) {
        return "joint '" + joint.name + "' on the path from the root to '" +
               model_.links_[static_cast<std::size_t>(arm.tip_link)].name +
               "' is movable but not the next arm joint";
      }
      if (joint.type == JointType::kPrismatic) return "arm joint '" + joint.name + "' is prismatic";
      const auto i = static_cast<std::size_t>(next);
      arm.T_pre[i] = T;
      arm.axis[i] = joint.axis_joint;
      arm.q_indices[i] = joint.q_index;
      arm.lower(next) = joint.limits.lower;
      arm.upper(next) = joint.limits.upper;
      T = Pose::Identity();
      ++next;
    }
    if (next != ArmChain::kDof) return "not all seven arm joints lie between the root and the tip";
    arm.T_post = T;
    Eigen::Matrix3d A_previous = Eigen::Matrix3d::Identity();
    for (std::size_t i = 0; i < static_cast<std::size_t>(ArmChain::kDof); ++i) {
      const Eigen::Matrix3d A =
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), arm.axis[i]).toRotationMatrix();
      arm.Z_pre[i] = Pose::Identity();
      arm.Z_pre[i].linear() = A_previous.transpose() * arm.T_pre[i].linear() * A;
      arm.Z_pre[i].translation() = A_previous.transpose() * arm.T_pre[i].translation();
      A_previous = A;
    }
    arm.Z_post = Pose::Identity();
    arm.Z_post.linear() = A_previous.transpose() * arm.T_post.linear();
    arm.Z_post.translation() = A_previous.transpose() * arm.T_post.translation();
    // Baxter SDK neutral pose (baxter_interface limb.py move_to_neutral).
    Eigen::Matrix<double, ArmChain::kDof, 1> neutral;
    neutral << 0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0;
    arm.neutral = neutral.cwiseMax(arm.lower).cwiseMin(arm.upper);
    return {};
  }

  void collect_fingers(int link, ArmChain& arm) {
    for (int j : model_.links_[static_cast<std::size_t>(link)].child_joints) {
      const Joint& joint = model_.joints_[static_cast<std::size_t>(j)];
      if (joint.type == JointType::kPrismatic) arm.finger_joints.push_back(j);
      collect_fingers(joint.child_link, arm);
    }
  }

  const urdf::ModelInterface& urdf_;
  std::string source_;
  RobotModel model_;
  std::vector<std::pair<std::size_t, std::string>> mimic_names_;
};

std::optional<int> RobotModel::find_link(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::optional<int> RobotModel::find_joint(const std::string& name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

int RobotModel::link_index(const std::string& name, const std::string& key) const {
  if (std::optional<int> i = find_link(name)) return *i;
  throw InputError(source_, key,
                   "unknown link '" + name + "' (robot '" + name_ + "' has " +
                       std::to_string(links_.size()) + " links)");
}

int RobotModel::joint_index(const std::string& name, const std::string& key) const {
  if (std::optional<int> i = find_joint(name)) return *i;
  throw InputError(source_, key,
                   "unknown joint '" + name + "' (robot '" + name_ + "' has " +
                       std::to_string(joints_.size()) + " joints)");
}

Eigen::VectorXd RobotModel::zero_configuration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(num_q());
  for (int i = 0; i < num_q(); ++i) {
    const JointLimits& lim = joints_[static_cast<std::size_t>(q_joints_[static_cast<std::size_t>(i)])].limits;
    q(i) = std::clamp(0.0, lim.lower, lim.upper);
  }
  return q;
}

Eigen::VectorXd RobotModel::lower_limits() const {
  Eigen::VectorXd v(num_q());
  for (int i = 0; i < num_q(); ++i) v(i) = joints_[static_cast<std::size_t>(q_joints_[static_cast<std::size_t>(i)])].limits.lower;
  return v;
}

Eigen::VectorXd RobotModel::upper_limits() const {
  Eigen::VectorXd v(num_q());
  for (int i = 0; i < num_q(); ++i) v(i) = joints_[static_cast<std::size_t>(q_joints_[static_cast<std::size_t>(i)])].limits.upper;
  return v;
}

const ArmChain& RobotModel::arm(const std::string& side, const std::string& key) const {
  std::string present;
  for (const ArmChain& a : arms_) {
    if (a.name == side) return a;
    present += (present.empty() ? "" : ", ") + a.name;
  }
  throw InputError(source_, key,
                   "robot '" + name_ + "' has no arm '" + side + "' (arms found: " +
                       (present.empty() ? "none" : present) +
                       "; an arm needs joints " + side + "_s0 ... " + side + "_w2)");
}

void apply_mimic_joints(const RobotModel& model, Eigen::VectorXd& q) {
  if (q.size() != model.num_q()) {
    throw std::invalid_argument("apply_mimic_joints: q has " + std::to_string(q.size()) +
                                " entries, expected " + std::to_string(model.num_q()));
  }
  for (const Joint& joint : model.joints()) {
    if (!joint.mimic) continue;
    const Joint& master = model.joint(joint.mimic->mimicked_joint);
    q(joint.q_index) = joint.mimic->multiplier * q(master.q_index) + joint.mimic->offset;
  }
}

namespace {

// Deepest element nesting accepted in a URDF. Real robot files nest 3-4 levels; TinyXML (which
// urdfdom uses) recurses once per level without a limit, so ~100k nested elements overflow the
// stack (found by fuzz/fuzz_urdf, tests/data/fuzz/urdf/deep_nesting.urdf).
constexpr int kMaxUrdfElementDepth = 256;

// Skips past `end` starting at `from`; returns npos when it never appears.
std::size_t skip_past(const std::string& xml, std::size_t from, const char* end) {
  const std::size_t at = xml.find(end, from);
  return at == std::string::npos ? at : at + std::char_traits<char>::length(end);
}

// Throws InputError when elements nest deeper than kMaxUrdfElementDepth. Malformed markup is
// left to urdfdom to reject: the scan only counts start tags minus end tags.
void check_urdf_nesting(const std::string& xml, const std::string& name_for_messages) {
  int depth = 0;
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_past(xml, i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_past(xml, i + 9, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      i = skip_past(xml, i + 2, "?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      i = skip_past(xml, i + 2, ">");
    } else if (xml.compare(i, 2, "</") == 0) {
      --depth;
      i = skip_past(xml, i + 2, ">");
    } else {
      // A start tag: find its closing '>' outside quoted attribute values.
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < xml.size(); ++j) {
        const char c = xml[j];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      if (j >= xml.size()) return;  // unterminated tag: urdfdom reports it
      if (xml[j - 1] != '/' && ++depth > kMaxUrdfElementDepth) {
        const auto line = 1 + std::count(xml.begin(),
                                         xml.begin() + static_cast<std::ptrdiff_t>(i), '\n');
        throw InputError(name_for_messages, "robot",
                         "XML elements nest deeper than " +
                             std::to_string(kMaxUrdfElementDepth) + " levels",
                         static_cast<int>(line));
      }
      i = j + 1;
    }
    if (i == std::string::npos) return;
  }
}

}  // namespace

RobotModel load_urdf_string(const std::string& xml, const std::string& name_for_messages) {
  check_urdf_nesting(xml, name_for_messages);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) {
    throw InputError(name_for_messages, "robot",
                     "not a valid URDF (urdfdom rejected it; its reason is logged above)");
  }
  return RobotModelBuilder(*urdf, name_for_messages).build();
}

RobotModel load_urdf_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  return load_urdf_string(text.str(), path);
}

}  // namespace holdfast
