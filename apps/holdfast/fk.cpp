// `holdfast fk`: forward kinematics of one link of a URDF, printed as one JSON object.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "holdfast/command.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/kinematics.hpp"
#include "holdfast/model/robot_model.hpp"

namespace holdfast::app {
namespace {

struct FkOptions {
  std::string urdf;
  std::string link;
  std::string joints;
};

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

double parse_value(const std::string& text, const std::string& entry) {
  const std::string t = trim(text);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(value)) {
    throw InputError("", "--joints",
                     "entry '" + entry + "': value '" + t + "' is not a finite number");
  }
  return value;
}

// --joints "name=value,name=value": sets q entries; joints not named stay at zero, and mimic
// joints not named follow their mimicked joint.
Eigen::VectorXd parse_joints(const RobotModel& model, const std::string& spec) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_q());
  std::set<int> named;
  std::size_t start = 0;
  while (!trim(spec).empty() && start <= spec.size()) {
    const std::size_t comma = spec.find(',', start);
    const std::string entry =
        trim(spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    start = comma == std::string::npos ? spec.size() + 1 : comma + 1;
    const std::size_t eq = entry.find('=');
    if (entry.empty() || eq == std::string::npos || eq == 0) {
      throw InputError("", "--joints",
                       "entry '" + entry + "' is not of the form name=value (in '" + spec + "')");
    }
    const std::string name = trim(entry.substr(0, eq));
    const int j = model.joint_index(name, "--joints");
    const Joint& joint = model.joint(j);
    if (!joint.movable()) {
      throw InputError("", "--joints", "joint '" + name + "' is fixed and takes no value");
    }
    if (!named.insert(j).second) {
      throw InputError("", "--joints", "joint '" + name + "' is given twice");
    }
    const double value = parse_value(entry.substr(eq + 1), entry);
    if (value < joint.limits.lower || value > joint.limits.upper) {
      std::cerr << "holdfast fk: note: " << name << "=" << value << " is outside its limits ["
                << joint.limits.lower << ", " << joint.limits.upper << "]\n";
    }
    q(joint.q_index) = value;
  }
  for (const Joint& joint : model.joints()) {
    if (!joint.mimic) continue;
    const int j = static_cast<int>(&joint - model.joints().data());
    if (named.count(j) != 0) continue;
    const Joint& master = model.joint(joint.mimic->mimicked_joint);
    q(joint.q_index) = joint.mimic->multiplier * q(master.q_index) + joint.mimic->offset;
  }
  return q;
}

int run_fk(const FkOptions& options) {
  const RobotModel model = load_urdf_file(options.urdf);
  const int link = model.link_index(options.link, "--link");
  const Eigen::VectorXd q = parse_joints(model, options.joints);
  KinematicsWorkspace ws(model);
  forward_kinematics(model, ws, q);
  const Pose& T_root_link = link_pose(model, ws, link);
  Eigen::Quaterniond quat(T_root_link.linear());
  quat.normalize();
  if (quat.w() < 0.0) quat.coeffs() = -quat.coeffs();  // one sign for a rotation: w >= 0
  const Eigen::Vector3d p = T_root_link.translation();
  nlohmann::ordered_json out;
  out["link"] = options.link;
  out["position"] = {p.x(), p.y(), p.z()};
  out["quaternion_xyzw"] = {quat.x(), quat.y(), quat.z(), quat.w()};
  std::cout << out.dump() << "\n";
  return kOk;
}

}  // namespace

Command register_fk(CLI::App& app) {
  auto options = std::make_shared<FkOptions>();
  CLI::App* sub = app.add_subcommand(
      "fk", "Forward kinematics: pose of a URDF link in the URDF's root frame, as JSON "
            "{\"link\", \"position\" [m], \"quaternion_xyzw\"}.");
  sub->add_option("--urdf", options->urdf, "URDF file")->required();
  sub->add_option("--link", options->link, "link name")->required();
  sub->add_option("--joints", options->joints,
                  "joint values name=value,... (rad or m); joints not named are at zero");
  return {sub, [options] { return run_fk(*options); }};
}

}  // namespace holdfast::app
