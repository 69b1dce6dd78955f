#include "holdfast/execute/physics_scene.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace holdfast {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& message) {
  throw std::invalid_argument("physics scene: " + field + ": " + message);
}

std::string str(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void check_size(const std::string& field, const Eigen::Vector3d& size_m) {
  if (!(size_m.minCoeff() > 0.0) || !size_m.allFinite()) {
    fail(field, "box sizes must be positive, got (" + str(size_m.x()) + ", " + str(size_m.y()) +
                    ", " + str(size_m.z()) + ")");
  }
}

void check_friction(const std::string& field, const FrictionCoefficients& f) {
  if (!(f.mu_static >= 0.0) || !(f.mu_dynamic >= 0.0) || f.mu_dynamic > f.mu_static) {
    fail(field, "need 0 <= mu_dynamic <= mu_static, got mu_static " + str(f.mu_static) +
                    ", mu_dynamic " + str(f.mu_dynamic));
  }
}

}  // namespace

void validate_physics_scene(const PhysicsScene& scene) {
  const PhysicsObject& o = scene.object;
  if (o.boxes.empty()) fail("object.boxes", "the object needs at least one box");
  for (const PlacedBox& b : o.boxes) check_size("object.boxes[" + b.name + "].size_m", b.size_m);
  if (!(o.mass_kg > 0.0)) fail("object.mass_kg", "must be positive, got " + str(o.mass_kg));
  const Eigen::Matrix3d I = o.inertia_com_kg_m2;
  if (!I.isApprox(I.transpose(), 1e-9) || !(I.diagonal().minCoeff() > 0.0)) {
    fail("object.inertia_com_kg_m2", "must be symmetric with a positive diagonal");
  }
  check_friction("object.friction", o.friction);
  for (const PhysicsSupport& s : scene.supports) {
    check_size("supports[" + s.box.name + "].size_m", s.box.size_m);
    check_friction("supports[" + s.box.name + "].friction", s.friction);
  }
  for (const PhysicsGripper& g : scene.grippers) {
    if (!(g.mass_kg > 0.0)) {
      fail("grippers[" + g.name + "].mass_kg", "must be positive, got " + str(g.mass_kg));
    }
    if (!(g.kp_N_per_m >= 0.0) || !(g.kd_N_s_per_m >= 0.0)) {
      fail("grippers[" + g.name + "].kp/kd", "gains must be >= 0, got kp " + str(g.kp_N_per_m) +
                                                 ", kd " + str(g.kd_N_s_per_m));
    }
    if (!g.centre_world_m.allFinite()) {
      fail("grippers[" + g.name + "].centre_world_m", "must be finite");
    }
  }
  for (const PhysicsFingerPad& p : scene.pads) {
    check_size("pads[" + p.name + "].size_m", p.size_m);
    if (p.gripper < -1 || p.gripper >= static_cast<int>(scene.grippers.size())) {
      fail("pads[" + p.name + "].gripper", "must be -1 or a grippers index below " +
                                               std::to_string(scene.grippers.size()) + ", got " +
                                               std::to_string(p.gripper));
    }
    if (p.gripper >= 0 && p.carrier_motion_world) {
      fail("pads[" + p.name + "].gripper", "a pad on a gripper cannot also have a carrier motion");
    }
    check_friction("pads[" + p.name + "].friction", p.friction);
    if (!(p.mass_kg > 0.0)) fail("pads[" + p.name + "].mass_kg", "must be positive, got " + str(p.mass_kg));
    if (std::abs(p.press_direction_world.norm() - 1.0) > 1e-9) {
      fail("pads[" + p.name + "].press_direction_world",
           "must be a unit vector, got norm " + str(p.press_direction_world.norm()));
    }
    if (!(p.contact_stiffness_N_per_m3 >= 0.0) || !std::isfinite(p.contact_stiffness_N_per_m3)) {
      fail("pads[" + p.name + "].contact_stiffness_N_per_m3",
           "must be finite and >= 0, got " + str(p.contact_stiffness_N_per_m3));
    }
    if (p.kp_N_per_m < 0.0 || p.kd_N_s_per_m < 0.0) {
      fail("pads[" + p.name + "].kp/kd", "gains must be >= 0, got kp " + str(p.kp_N_per_m) +
                                             ", kd " + str(p.kd_N_s_per_m));
    }
  }
  for (const ExternalLoad& l : scene.loads) {
    if (!l.wrench_tool) fail("loads[" + l.name + "].wrench_tool", "is empty");
  }
  if (scene.robot) {
    const PhysicsRobot& r = *scene.robot;
    if (r.model == nullptr) fail("robot.model", "is null");
    const long n = r.model->num_q();
    if (r.q_initial.size() != n || r.q_reference.size() != n) {
      fail("robot.q_initial/q_reference", "need " + std::to_string(n) + " entries, got " +
                                              std::to_string(r.q_initial.size()) + " and " +
                                              std::to_string(r.q_reference.size()));
    }
    for (const JointForceCommand& f : r.force_commands) {
      if (f.q_index < 0 || f.q_index >= n || !f.force) {
        fail("robot.force_commands", "q_index " + std::to_string(f.q_index) +
                                         " must be in [0, " + std::to_string(n) +
                                         ") with a force function");
      }
    }
    for (const std::string& link : r.contact_links) {
      if (!r.model->find_link(link)) fail("robot.contact_links", "unknown link '" + link + "'");
    }
    check_friction("robot.friction", r.friction);
  }
  const ContactSettings& c = scene.contact;
  if (!(c.target_penetration_m > 0.0)) {
    fail("contact.target_penetration_m", "must be positive, got " + str(c.target_penetration_m));
  }
  if (!(c.transition_speed_mps > 0.0) || c.transition_speed_mps > 1e-4) {
    fail("contact.transition_speed_mps",
         "must be in (0, 1e-4] m/s (resting objects creep otherwise), got " +
             str(c.transition_speed_mps));
  }
}

ResolvedContact resolve_contact(const PhysicsScene& scene) {
  ResolvedContact r;
  const double g = scene.gravity_world_mps2.norm() > 0.0 ? scene.gravity_world_mps2.norm() : 9.81;
  const double pen = scene.contact.target_penetration_m;
  if (scene.contact.stiffness_N_per_m3 > 0.0) {
    r.stiffness_N_per_m3 = scene.contact.stiffness_N_per_m3;
  } else {
    // k = W / (A pen) over the largest face of the object's boxes.
    double area = 0.0;
    for (const PlacedBox& b : scene.object.boxes) {
      const Eigen::Vector3d s = b.size_m;
      area = std::max({area, s.x() * s.y(), s.y() * s.z(), s.x() * s.z()});
    }
    r.stiffness_N_per_m3 = scene.object.mass_kg * g / (area * pen);
  }
  r.dissipation_s_per_m = scene.contact.dissipation_s_per_m > 0.0
                              ? scene.contact.dissipation_s_per_m
                              : 1.0 / std::sqrt(g * pen);
  return r;
}

Eigen::Matrix3d solid_box_inertia(double mass_kg, const Eigen::Vector3d& size_m) {
  const Eigen::Vector3d s2 = size_m.cwiseProduct(size_m);
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  I(0, 0) = mass_kg * (s2.y() + s2.z()) / 12.0;
  I(1, 1) = mass_kg * (s2.x() + s2.z()) / 12.0;
  I(2, 2) = mass_kg * (s2.x() + s2.y()) / 12.0;
  return I;
}

}  // namespace holdfast
