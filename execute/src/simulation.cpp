#include "holdfast/execute/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <Simbody.h>

#include "cvode_simbody.hpp"
#include "robot_tree.hpp"
#include "simtk_convert.hpp"
#include "holdfast/execute/box_contact.hpp"

namespace holdfast {
namespace {

using detail::from_simtk;
using detail::to_simtk;

ContactLaw make_law(const ResolvedContact& rc, double vt, const FrictionCoefficients& a,
                    const FrictionCoefficients& b) {
  ContactLaw law;
  law.stiffness_N_per_m3 = rc.stiffness_N_per_m3;
  law.dissipation_s_per_m = rc.dissipation_s_per_m;
  // The pair's friction is the smaller of the two surfaces' coefficients.
  law.mu_static = std::min(a.mu_static, b.mu_static);
  law.mu_dynamic = std::min(a.mu_dynamic, b.mu_dynamic);
  law.transition_speed_mps = vt;
  return law;
}

// A box fixed on a body, seen at one instant.
ContactBox box_on_body(const Pose& T_world_body, const Eigen::Vector3d& w_world,
                       const Eigen::Vector3d& v_origin_world, const PlacedBox& box) {
  ContactBox cb;
  cb.T_world_box = T_world_body * box.T_frame_box;
  cb.half_size_m = 0.5 * box.size_m;
  cb.angular_velocity_world_rad_s = w_world;
  cb.linear_velocity_world_mps =
      v_origin_world + w_world.cross(cb.T_world_box.translation() - T_world_body.translation());
  return cb;
}

// A pad carrier's rigid displacement D(t) (physics_scene.hpp) and its velocity: a point fixed
// on the carrier at world position x moves at v_origin + w x (x - D.translation()).
struct CarrierMotion {
  Pose D = Pose::Identity();
  Eigen::Vector3d angular_velocity_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d origin_velocity_world = Eigen::Vector3d::Zero();  // of D.translation()
};

CarrierMotion carrier_motion_at(const std::function<Pose(double)>& motion, double t) {
  CarrierMotion c;
  if (!motion) return c;
  constexpr double h = 1e-5;  // central differences (see physics_scene.hpp)
  c.D = motion(t);
  const Pose a = motion(t - h);
  const Pose b = motion(t + h);
  c.origin_velocity_world = (b.translation() - a.translation()) / (2.0 * h);
  // w^ = R_dot R^T; its antisymmetric part's vector.
  const Eigen::Matrix3d W = (b.linear() - a.linear()) / (2.0 * h) * c.D.linear().transpose();
  c.angular_velocity_world =
      0.5 * Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
  return c;
}

// The Simbody system of a scene. Subsystems refer to `system`, so the model is not movable.
struct Model {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Free object;
  std::vector<SimTK::MobilizedBody::Translation> grippers;  // body frame = world at q = 0
  std::vector<double> gripper_load_kg;                      // each gripper with its pads
  std::vector<SimTK::MobilizedBody::Slider> pads;
  std::vector<PlacedBox> pad_boxes;  // each pad's box in its own body frame (identity pose)
  std::vector<ContactLaw> support_laws;
  std::vector<ContactLaw> pad_laws;
  std::vector<std::vector<ContactLaw>> pad_support_laws;  // [pad][support], touches_supports pads
  // The robot, if the scene has one, and the boxes of its contact links.
  struct RobotBox {
    int link = -1;
    PlacedBox box;  // T_frame_box = T_link_box; name = LINK/SHAPE
  };
  detail::RobotTree robot;
  std::vector<RobotBox> robot_boxes;
  ContactLaw robot_law;

  explicit Model(const PhysicsScene& scene);
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
};

enum class OtherKind { Support, Pad, Robot };

// What a pair's other box is attached to at one instant.
struct OtherBody {
  OtherKind kind = OtherKind::Support;
  std::size_t index = 0;                    // support, pad or robot box index
  SimTK::MobilizedBodyIndex body;           // invalid for supports (ground)
  // Where the force on the body is applied: in the body's SIMBODY frame, which for a pad on a
  // moving carrier is the carrier's (R_sim_world rotates world vectors into it).
  Eigen::Vector3d origin_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_centre_world = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_sim_world = Eigen::Matrix3d::Identity();
};

// Pad p's box as the contact sees it (world) and where its force goes (OtherBody).
OtherBody pad_contact_box(const PhysicsScene& scene, const Model& model, const SimTK::State& state,
                          std::size_t p, ContactBox& pad) {
  const SimTK::MobilizedBody& mb = model.pads[p];
  const Pose T_wb = from_simtk(mb.getBodyTransform(state));
  const SimTK::SpatialVec V = mb.getBodyVelocity(state);
  pad = box_on_body(T_wb, from_simtk(V[0]), from_simtk(V[1]), model.pad_boxes[p]);
  OtherBody other;
  other.kind = OtherKind::Pad;
  other.index = p;
  other.body = mb.getMobilizedBodyIndex();
  other.origin_world = T_wb.translation();
  other.box_centre_world = pad.T_world_box.translation();
  if (scene.pads[p].carrier_motion_world) {
    // The slider's Simbody pose is relative to the carrier; the contact sees the pad where the
    // carrier has taken it, moving with the carrier's velocity added.
    const CarrierMotion c = carrier_motion_at(scene.pads[p].carrier_motion_world, state.getTime());
    const Eigen::Matrix3d& R = c.D.linear();
    pad.T_world_box = c.D * pad.T_world_box;
    pad.linear_velocity_world_mps =
        c.origin_velocity_world +
        c.angular_velocity_world.cross(pad.T_world_box.translation() - c.D.translation()) +
        R * pad.linear_velocity_world_mps;  // the box centre's velocity on the slider
    pad.angular_velocity_world_rad_s = c.angular_velocity_world + R * pad.angular_velocity_world_rad_s;
    other.R_sim_world = R.transpose();
  }
  return other;
}

// Visits every (object box, support / pad / robot box) pair with its current contact:
// visit(object_box_index, other, result, T_world_object).
template <class Visit>
void for_each_contact(const PhysicsScene& scene, const Model& model, const SimTK::State& state,
                      Visit&& visit) {
  const Pose T_wo = from_simtk(model.object.getBodyTransform(state));
  const SimTK::SpatialVec V_o = model.object.getBodyVelocity(state);
  const Eigen::Vector3d w_o = from_simtk(V_o[0]);
  const Eigen::Vector3d v_o = from_simtk(V_o[1]);
  auto moving = [&](const SimTK::MobilizedBody& mb, const PlacedBox& box, OtherKind kind,
                    std::size_t index, ContactBox& cb) {
    const Pose T_wb = from_simtk(mb.getBodyTransform(state));
    const SimTK::SpatialVec V = mb.getBodyVelocity(state);
    cb = box_on_body(T_wb, from_simtk(V[0]), from_simtk(V[1]), box);
    OtherBody other;
    other.kind = kind;
    other.index = index;
    other.body = mb.getMobilizedBodyIndex();
    other.origin_world = T_wb.translation();
    other.box_centre_world = cb.T_world_box.translation();
    return other;
  };
  for (std::size_t i = 0; i < scene.object.boxes.size(); ++i) {
    const ContactBox object_box = box_on_body(T_wo, w_o, v_o, scene.object.boxes[i]);
    for (std::size_t j = 0; j < scene.supports.size(); ++j) {
      ContactBox support;
      support.T_world_box = scene.supports[j].box.T_frame_box;
      support.half_size_m = 0.5 * scene.supports[j].box.size_m;
      OtherBody other;
      other.index = j;
      visit(i, other, compute_box_contact(support, object_box, model.support_laws[j]), T_wo);
    }
    for (std::size_t p = 0; p < model.pads.size(); ++p) {
      ContactBox pad;
      const OtherBody other = pad_contact_box(scene, model, state, p, pad);
      visit(i, other, compute_box_contact(pad, object_box, model.pad_laws[p]), T_wo);
    }
    for (std::size_t k = 0; k < model.robot_boxes.size(); ++k) {
      const Model::RobotBox& rb = model.robot_boxes[k];
      ContactBox link_box;
      const OtherBody other =
          moving(model.robot.link_bodies[static_cast<std::size_t>(rb.link)], rb.box,
                 OtherKind::Robot, k, link_box);
      visit(i, other, compute_box_contact(link_box, object_box, model.robot_law), T_wo);
    }
  }
}

// Torque about a body's origin from a wrench taken about a point c (all world).
SimTK::SpatialVec spatial_force(const Wrench& w_about_c, const Eigen::Vector3d& c,
                                const Eigen::Vector3d& origin) {
  const Eigen::Vector3d torque = w_about_c.torque_Nm + (c - origin).cross(w_about_c.force_N);
  return SimTK::SpatialVec(to_simtk(torque), to_simtk(w_about_c.force_N));
}

// The project's contact, the pads' drives and the external loads, inside Simbody's force
// framework (Force::Custom): equal and opposite spatial forces on both bodies of a pair.
class SceneForce : public SimTK::Force::Custom::Implementation {
 public:
  SceneForce(const PhysicsScene& scene, const Model& model) : scene_(scene), model_(model) {}

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& /*particle_forces*/,
                 SimTK::Vector& mobility_forces) const override {
    const SimTK::MobilizedBodyIndex object_index = model_.object.getMobilizedBodyIndex();
    for_each_contact(scene_, model_, state,
                     [&](std::size_t i, const OtherBody& other, const BoxContactResult& r,
                         const Pose& T_wo) {
                       if (!r.touching || r.quadrature_points == 0) return;
                       const Eigen::Vector3d c_obj =
                           (T_wo * scene_.object.boxes[i].T_frame_box).translation();
                       body_forces[object_index] +=
                           spatial_force(r.wrench_on_object_world, c_obj, T_wo.translation());
                       if (other.body.isValid()) {
                         // (a carrier's pad: the wrench in the carrier's frame; the slider
                         // takes its axial part, the carrier the rest)
                         Wrench w = r.wrench_on_other_world;
                         w.force_N = other.R_sim_world * w.force_N;
                         w.torque_Nm = other.R_sim_world * w.torque_Nm;
                         body_forces[other.body] +=
                             spatial_force(w, other.box_centre_world, other.origin_world);
                       }
                     });
    // Pads that touch the supports (a fingertip that slips off the object meets the table).
    for (std::size_t p = 0; p < model_.pads.size(); ++p) {
      if (model_.pad_support_laws[p].empty()) continue;
      ContactBox pad;
      const OtherBody other = pad_contact_box(scene_, model_, state, p, pad);
      for (std::size_t j = 0; j < scene_.supports.size(); ++j) {
        ContactBox support;
        support.T_world_box = scene_.supports[j].box.T_frame_box;
        support.half_size_m = 0.5 * scene_.supports[j].box.size_m;
        const BoxContactResult r = compute_box_contact(support, pad, model_.pad_support_laws[p][j]);
        if (!r.touching || r.quadrature_points == 0) continue;
        Wrench w = r.wrench_on_object_world;  // on the pad, about its box centre
        w.force_N = other.R_sim_world * w.force_N;
        w.torque_Nm = other.R_sim_world * w.torque_Nm;
        body_forces[other.body] += spatial_force(w, other.box_centre_world, other.origin_world);
      }
    }
    const double t = state.getTime();
    for (std::size_t g = 0; g < model_.grippers.size(); ++g) {
      // Commanded force + position hold + gravity compensation of the gripper and its pads.
      const PhysicsGripper& gripper = scene_.grippers[g];
      const Eigen::Vector3d x = from_simtk(model_.grippers[g].getQ(state));
      const Eigen::Vector3d v = from_simtk(model_.grippers[g].getU(state));
      Eigen::Vector3d f =
          gripper.force_world_N ? gripper.force_world_N(t) : Eigen::Vector3d::Zero();
      f += -gripper.kp_N_per_m * x - gripper.kd_N_s_per_m * v -
           model_.gripper_load_kg[g] * scene_.gravity_world_mps2;
      for (int i = 0; i < 3; ++i) {
        model_.grippers[g].applyOneMobilityForce(state, i, f[i], mobility_forces);
      }
    }
    for (std::size_t p = 0; p < model_.pads.size(); ++p) {
      const PhysicsFingerPad& pad = scene_.pads[p];
      const double q = model_.pads[p].getOneQ(state, 0);
      const double u = model_.pads[p].getOneU(state, 0);
      double f = pad.force_N ? pad.force_N(t) : 0.0;
      const double q_ref = pad.position_m ? pad.position_m(t) : 0.0;
      f += pad.kp_N_per_m * (q_ref - q) - pad.kd_N_s_per_m * u;
      if (pad.max_drive_force_N > 0.0) f = std::min(f, pad.max_drive_force_N);
      f -= pad.mass_kg * scene_.gravity_world_mps2.dot(pad.press_direction_world);
      model_.pads[p].applyOneMobilityForce(state, 0, f, mobility_forces);
    }
    if (scene_.robot) {
      // Joint PD (or force commands) + gravity compensation, saturated at the effort limits.
      std::vector<double> tau;
      std::vector<double> raw;
      detail::robot_control_torques(model_.matter, model_.robot, scene_.robot->q_reference,
                                    scene_.robot->control, scene_.gravity_world_mps2, state, tau,
                                    raw);
      for (std::size_t k = 0; k < tau.size(); ++k) {
        model_.robot.joints[k].mobod.applyOneMobilityForce(state, 0, tau[k], mobility_forces);
      }
    }
    if (!scene_.loads.empty()) {
      const Pose T_wo = from_simtk(model_.object.getBodyTransform(state));
      for (const ExternalLoad& load : scene_.loads) {
        const Pose T_wt = T_wo * load.T_object_tool;
        const Wrench w_tool = load.wrench_tool(t);
        Wrench w_world;  // about the tool origin, world axes
        w_world.force_N = load.world_axes ? w_tool.force_N : Eigen::Vector3d(T_wt.linear() * w_tool.force_N);
        w_world.torque_Nm =
            load.world_axes ? w_tool.torque_Nm : Eigen::Vector3d(T_wt.linear() * w_tool.torque_Nm);
        body_forces[object_index] += spatial_force(w_world, T_wt.translation(), T_wo.translation());
      }
    }
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& /*state*/) const override { return 0.0; }

 private:
  const PhysicsScene& scene_;
  const Model& model_;
};

Model::Model(const PhysicsScene& scene) {
  const ResolvedContact rc = resolve_contact(scene);
  const double vt = scene.contact.transition_speed_mps;
  SimTK::Force::UniformGravity(forces, matter, to_simtk(scene.gravity_world_mps2));

  const PhysicsObject& o = scene.object;
  const SimTK::Body::Rigid object_body(
      detail::mass_properties(o.mass_kg, o.com_object_m, o.inertia_com_kg_m2));
  object = SimTK::MobilizedBody::Free(matter.Ground(), SimTK::Transform(), object_body,
                                      SimTK::Transform());

  for (const PhysicsSupport& s : scene.supports) {
    support_laws.push_back(make_law(rc, vt, o.friction, s.friction));
  }
  for (const PhysicsGripper& g : scene.grippers) {
    // (it only translates: its inertia, that of a 5 cm cube, never acts)
    const SimTK::Body::Rigid gripper_body(detail::mass_properties(
        g.mass_kg, g.centre_world_m,
        solid_box_inertia(g.mass_kg, Eigen::Vector3d::Constant(0.05))));
    grippers.emplace_back(matter.Ground(), SimTK::Transform(), gripper_body, SimTK::Transform());
    gripper_load_kg.push_back(g.mass_kg);
  }
  for (const PhysicsFingerPad& p : scene.pads) {
    const SimTK::Body::Rigid pad_body(detail::mass_properties(
        p.mass_kg, Eigen::Vector3d::Zero(), solid_box_inertia(p.mass_kg, p.size_m)));
    // Slider along the press direction: M's x axis is that direction seen in the pad frame, and
    // F = T_world_pad * X_BM so that q = 0 puts the pad at T_world_pad.
    const Eigen::Vector3d axis_pad = p.T_world_pad.linear().transpose() * p.press_direction_world;
    const SimTK::Transform X_BM(SimTK::Rotation(SimTK::UnitVec3(to_simtk(axis_pad)), SimTK::XAxis),
                                SimTK::Vec3(0));
    const SimTK::Transform X_GF = to_simtk(p.T_world_pad) * X_BM;
    // On a gripper the slider's frame is the same: the gripper's body frame is the world's at
    // its start.
    if (p.gripper >= 0) {
      pads.emplace_back(grippers[static_cast<std::size_t>(p.gripper)], X_GF, pad_body, X_BM);
      gripper_load_kg[static_cast<std::size_t>(p.gripper)] += p.mass_kg;
    } else {
      pads.emplace_back(matter.Ground(), X_GF, pad_body, X_BM);
    }
    PlacedBox box;
    box.name = p.name;
    box.size_m = p.size_m;
    pad_boxes.push_back(box);
    pad_laws.push_back(make_law(rc, vt, o.friction, p.friction));
    if (p.contact_stiffness_N_per_m3 > 0.0) pad_laws.back().stiffness_N_per_m3 = p.contact_stiffness_N_per_m3;
    pad_support_laws.emplace_back();
    if (p.touches_supports) {
      for (const PhysicsSupport& s : scene.supports) {
        pad_support_laws.back().push_back(make_law(rc, vt, p.friction, s.friction));
      }
    }
  }
  if (scene.robot) {
    const PhysicsRobot& r = *scene.robot;
    robot = detail::add_robot_tree(matter, *r.model, r.T_world_root);
    for (const JointForceCommand& command : r.force_commands) {
      for (detail::DrivenJoint& j : robot.joints) {
        if (j.q_index == command.q_index) j.force_command = command.force;
      }
    }
    for (const std::string& name : r.contact_links) {
      const int link = *r.model->find_link(name);  // validated by validate_physics_scene
      for (const PlacedShape& shape : r.model->link(link).collision_shapes) {
        const auto* b = std::get_if<BoxShape>(&shape.shape);
        if (b == nullptr) continue;  // only boxes take part in contact
        RobotBox rb;
        rb.link = link;
        rb.box.name = name + "/" + shape.name;
        rb.box.T_frame_box = shape.T_parent_shape;
        rb.box.size_m = b->size_m;
        robot_boxes.push_back(rb);
      }
    }
    robot_law = make_law(rc, vt, o.friction, r.friction);
  }
  // Force::Custom takes ownership of the implementation (Simbody's API).
  SimTK::Force::Custom(forces, new SceneForce(scene, *this));
}

ObjectSample sample_of(const Model& model, const SimTK::State& state) {
  ObjectSample s;
  s.time_s = state.getTime();
  s.T_world_object = from_simtk(model.object.getBodyTransform(state));
  const SimTK::SpatialVec V = model.object.getBodyVelocity(state);
  s.angular_velocity_world_rad_s = from_simtk(V[0]);
  s.linear_velocity_world_mps = from_simtk(V[1]);
  return s;
}

std::string str(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

double rotation_angle_between(const Pose& T_a, const Pose& T_b) {
  const Eigen::Matrix3d R = T_a.linear().transpose() * T_b.linear();
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  return std::acos(c);
}

void validate_integrator_settings(const IntegratorSettings& s, const ContactSettings& contact) {
  auto fail = [](const std::string& field, double value, const std::string& expected) {
    throw std::invalid_argument("integrator settings: " + field + " = " + str(value) + ": " +
                                expected);
  };
  if (!(s.relative_tolerance > 0.0)) fail("relative_tolerance", s.relative_tolerance, "must be > 0");
  if (!(s.absolute_tolerance_q > 0.0)) fail("absolute_tolerance_q", s.absolute_tolerance_q, "must be > 0");
  if (!(s.absolute_tolerance_u > 0.0)) fail("absolute_tolerance_u", s.absolute_tolerance_u, "must be > 0");
  if (s.absolute_tolerance_u > contact.transition_speed_mps / 100.0 * (1.0 + 1e-12)) {
    fail("absolute_tolerance_u", s.absolute_tolerance_u,
         "must be <= transition speed / 100 = " + str(contact.transition_speed_mps / 100.0) +
             " (sliding starts late otherwise)");
  }
  if (!(s.max_step_s > 0.0)) fail("max_step_s", s.max_step_s, "must be > 0");
  if (s.max_steps <= 0) fail("max_steps", static_cast<double>(s.max_steps), "must be > 0");
  if (!(s.output_interval_s > 0.0)) fail("output_interval_s", s.output_interval_s, "must be > 0");
  if (!(s.projection_accuracy > 0.0)) fail("projection_accuracy", s.projection_accuracy, "must be > 0");
}

SimulationResult simulate(const PhysicsScene& scene, const IntegratorSettings& settings,
                          double duration_s, const StopCondition& stop) {
  validate_physics_scene(scene);
  validate_integrator_settings(settings, scene.contact);
  if (!(duration_s > 0.0)) {
    throw std::invalid_argument("simulate: duration_s = " + str(duration_s) + ": must be > 0");
  }
  const auto wall_start = std::chrono::steady_clock::now();
  const Model model(scene);
  SimTK::State state = model.system.realizeTopology();
  model.system.realizeModel(state);
  model.object.setQToFitTransform(state, to_simtk(scene.object.T_world_object));
  model.object.setUToFitVelocity(
      state, SimTK::SpatialVec(to_simtk(scene.object.angular_velocity_world_rad_s),
                               to_simtk(scene.object.linear_velocity_world_mps)));
  if (scene.robot) {
    for (const detail::DrivenJoint& j : model.robot.joints) {
      j.mobod.setOneQ(state, 0, scene.robot->q_initial[j.q_index]);
    }
  }
  model.system.realize(state, SimTK::Stage::Velocity);

  SimulationResult result;
  const Pose T_initial = scene.object.T_world_object;
  // Records a sample; false when `stop` holds there (status and message set).
  auto record = [&](const SimTK::State& s) {
    result.trajectory.push_back(sample_of(model, s));
    const ObjectSample& sample = result.trajectory.back();
    const Pose& T = sample.T_world_object;
    result.max_translation_drift_m = std::max(
        result.max_translation_drift_m, (T.translation() - T_initial.translation()).norm());
    result.max_rotation_drift_rad =
        std::max(result.max_rotation_drift_rad, rotation_angle_between(T_initial, T));
    if (!stop || !stop(sample)) return true;
    result.status = SimulationStatus::Stopped;
    result.message = "stopped at t = " + str(sample.time_s) + " s by the caller's condition";
    return false;
  };
  const bool go_on = record(state);

  const long n_out = std::max(1L, static_cast<long>(std::ceil(duration_s / settings.output_interval_s - 1e-9)));
  auto output_time = [&](long k) { return k == n_out ? duration_s : k * settings.output_interval_s; };
  SimTK::State final_state;

  if (settings.kind == IntegratorKind::Cvode) {
    detail::CvodeSimbodyIntegrator integrator(model.system, state, settings);
    for (long k = 1; k <= n_out && go_on; ++k) {
      const bool ok = integrator.advance_to(output_time(k));
      if (!ok) {
        record(integrator.state());
        result.status = SimulationStatus::IntegratorFailed;
        result.message = integrator.message();
        break;
      }
      if (!record(integrator.state())) break;
    }
    result.counts = integrator.counts();
    final_state = integrator.state();
  } else {
    std::unique_ptr<SimTK::Integrator> integrator;
    if (settings.kind == IntegratorKind::SimbodyCPodes) {
      integrator = std::make_unique<SimTK::CPodesIntegrator>(model.system, SimTK::CPodes::BDF,
                                                            SimTK::CPodes::Newton);
    } else {
      integrator = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(model.system);
    }
    integrator->setAccuracy(settings.relative_tolerance);
    integrator->setConstraintTolerance(settings.projection_accuracy);
    integrator->setMaximumStepSize(settings.max_step_s);
    SimTK::TimeStepper stepper(model.system, *integrator);
    stepper.initialize(state);
    try {
      for (long k = 1; k <= n_out && go_on; ++k) {
        stepper.stepTo(output_time(k));
        SimTK::State s = integrator->getState();
        model.system.realize(s, SimTK::Stage::Velocity);
        if (!record(s)) break;
      }
    } catch (const std::exception& e) {
      // Simbody reports an integrator failure by throwing; here it is an expected result.
      result.status = SimulationStatus::IntegratorFailed;
      result.message = e.what();
    }
    result.counts.rhs_evaluations = integrator->getNumRealizations();
    result.counts.steps = integrator->getNumStepsTaken();
    final_state = integrator->getState();
  }

  model.system.realize(final_state, SimTK::Stage::Velocity);
  for_each_contact(scene, model, final_state,
                   [&](std::size_t i, const OtherBody& other, const BoxContactResult& r,
                       const Pose&) {
                     ContactSummary c;
                     c.object_box = scene.object.boxes[i].name;
                     c.other = other.kind == OtherKind::Support ? scene.supports[other.index].box.name
                               : other.kind == OtherKind::Pad   ? scene.pads[other.index].name
                                                                : model.robot_boxes[other.index].box.name;
                     c.touching = r.touching && r.quadrature_points > 0;
                     c.normal_force_N = r.normal_force_N;
                     c.friction_force_N = r.friction_force_N;
                     c.area_m2 = r.area_m2;
                     c.max_penetration_m = r.max_penetration_m;
                     c.max_slip_speed_mps = r.max_slip_speed_mps;
                     c.force_on_object_world_N = r.wrench_on_object_world.force_N;
                     result.final_contacts.push_back(c);
                   });
  result.counts.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace holdfast
