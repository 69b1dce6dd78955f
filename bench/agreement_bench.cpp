// Measured agreement (issue 10): the QP verdict (Eq. 2 margin >= 1 at the applied scale) against
// the simulated verdict (check_candidate_operation: settle, ramp, hold, ramp down, drift) on
// real sampled candidates of the four example scenes (coarse resolution, with the robot's
// kinematic filter). Pairs (candidate, accessible operation) with a finite positive QP margin m
// at scale 1 are drawn seeded, stratified by the margin at the applied scale: for a target t
// drawn uniformly in a stratum the operation is scaled by m / t, so its margin there is t.
// Plain program: agreement_bench [pairs_per_scene_and_stratum=10] [seed=7]
// [robust|limit|planned|compare] [pad_face_m] [capped|uncapped]
// (press force mode, see candidate_check.hpp; compare: every pair simulated with the limit AND
// the robust press force, both tables printed from the same run);
// Adding any of the words `patch`, `twist`, `pressure` (issue 10) also computes every pair's
// QP margin under that friction model (StabilitySettings::friction_model; pressure is the
// planner's default, the pairs are drawn with the corner model: corner_scene) and prints the
// tables for each beside the corner model's, then for the smallest margin of all the models,
// from the same pairs and the same simulations (the simulation and the pair draw use the
// corner model, unchanged);
// agreement_bench debug SCENE CAND OP SCALE;
// agreement_bench verify PLAN.json SCENE.yaml: verify_plan's operations with the limit and the
// robust press force (motions not replayed).
// agreement_bench trace SCENE CAND OP MARGIN / forces SCENE CAND OP MARGIN T: why one pair
// disagrees (see trace_pair, forces_pair). SCENE: the listing's name or its index 0-3.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "holdfast/execute/candidate_check.hpp"
#include "holdfast/execute/plan_verify.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/candidate.hpp"
#include "holdfast/plan/sampler.hpp"
#include "holdfast/plan/stability.hpp"

namespace {

using namespace holdfast;

const char* const kScenes[] = {"rectangle_cut", "stool", "chair_assembly", "wave_cut"};
struct Stratum {
  const char* name;
  double lo, hi;
};
const Stratum kStrata[] = {{"< 0.7", 0.3, 0.7},     {"0.7-0.9", 0.7, 0.9}, {"0.9-1.1", 0.9, 1.1},
                           {"1.1-1.3", 1.1, 1.3},   {"> 1.3", 1.3, 2.5}};

struct PoolEntry {
  std::size_t candidate = 0;
  std::size_t operation = 0;
  double margin = 0.0;  // at scale 1
};

struct PairResult {
  int scene = 0;
  int stratum = 0;
  std::size_t candidate = 0;
  std::size_t operation = 0;
  double margin_applied = 0.0;
  double scale = 0.0;
  bool qp_stable = false;
  bool qp_status_stable = false;  // check_stability's status at the applied scale
  bool sim_stable = false;
  // Per extra friction model (run()'s `extra_models`): its QP margin at the applied scale and
  // check_stability's status there.
  std::vector<double> margin_extra_applied;
  std::vector<char> qp_extra_status_stable;
  double margin_corner_applied = std::numeric_limits<double>::quiet_NaN();  // for the listings
  OperationCheckResult sim;
  double wall_s = 0.0;
  std::string robot;  // e.g. "L:grasp R:press"
};

std::string robot_summary(const Candidate& c) {
  std::string s;
  for (const RobotContact& r : c.profile.robot) {
    if (!s.empty()) s += ' ';
    s += (r.arm == Arm::left ? "L:" : "R:");
    s += to_string(r.kind);
  }
  return s.empty() ? "-" : s;
}

void print_row(const char* label, const std::vector<const PairResult*>& rows) {
  int n = 0, agree = 0, qp_s = 0, sim_s = 0, qs_su = 0, qu_ss = 0;
  double wall = 0.0;
  for (const PairResult* r : rows) {
    ++n;
    agree += r->qp_stable == r->sim_stable;
    qp_s += r->qp_stable;
    sim_s += r->sim_stable;
    qs_su += r->qp_stable && !r->sim_stable;
    qu_ss += !r->qp_stable && r->sim_stable;
    wall += r->wall_s;
  }
  if (n == 0) {
    std::printf("%-22s %5d\n", label, 0);
    return;
  }
  std::printf("%-22s %5d %7d %7d %7d %7d %9.1f %% %10.3f\n", label, n, qp_s, sim_s, qs_su, qu_ss,
              100.0 * agree / n, wall / n);
}

}  // namespace

// The scene and candidates of one pair of the listing (the bench's sampling: coarse, seed 1).
struct OnePair {
  Scene scene;
  SampledCandidates sampled;
};

// A scene of the listings by name (rectangle_cut, stool, chair_assembly, wave_cut) or by its
// index 0-3; anything else is an error naming what was given.
int scene_index(const std::string& text) {
  constexpr int kCount = static_cast<int>(sizeof(kScenes) / sizeof(kScenes[0]));
  for (int i = 0; i < kCount; ++i) {
    if (text == kScenes[i] || text == std::to_string(i)) return i;
  }
  throw std::invalid_argument("scene '" + text +
                              "': expected rectangle_cut, stool, chair_assembly, wave_cut or 0-3");
}

// An example scene with the paper's corner model as its stability settings: the pairs are drawn
// and stratified by the corner model's margin (and the simulation's commanded grasps take its
// distribution), as in every figure measured before the planner's default became the pressure
// model; the words `pressure`, `patch`, `twist` judge the other models on the same pairs.
Scene corner_scene(const std::string& name) {
  Scene scene = load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml");
  scene.settings.stability.friction_model = FrictionModel::corners;
  return scene;
}

OnePair one_pair(int si, std::size_t c, std::size_t k) {
  OnePair pair{corner_scene(kScenes[si]), {}};
  const RobotModel robot = load_urdf_file(pair.scene.urdf_path.string());
  CandidateSamplerSettings ss;
  ss.resolution = SamplerResolution::coarse;
  ss.seed = 1;
  ss.threads = 2;
  pair.sampled =
      sample_candidates({pair.scene.object, pair.scene.environment, pair.scene.task, &robot}, ss);
  if (c >= pair.sampled.candidates.size() || k >= pair.scene.task.operations.size()) {
    throw std::out_of_range("candidate " + std::to_string(c) + " or operation " +
                            std::to_string(k) + " out of range for " + kScenes[si]);
  }
  return pair;
}

// agreement_bench debug SCENE CANDIDATE OPERATION SCALE: one pair in both press modes.
int debug_pair(int si, std::size_t c, std::size_t k, double scale) {
  const OnePair pair = one_pair(si, c, k);
  const Scene& scene = pair.scene;
  const Candidate& cand = pair.sampled.candidates.at(c);
  const Operation& op = scene.task.operations.at(k);
  const PlannedPressForces p = planned_press_forces(scene.object, scene.environment, cand, op, scale);
  std::printf("margin %.4f ok %d\n", p.qp_margin, p.ok);
  for (std::size_t i = 0; i < p.loaded_N.size(); ++i)
    std::printf("robot %zu %s f0 %.3f f1 %.3f\n", i, to_string(cand.profile.robot[i].kind),
                p.gravity_only_N[i], p.loaded_N[i]);
  std::printf("env contacts %zu\n", cand.profile.environment.size());
  const Eigen::Vector3d to = cand.T_world_object.translation();
  std::printf("T_world_object t %.3f %.3f %.3f\n", to.x(), to.y(), to.z());
  std::cout << "R_wo\n" << cand.T_world_object.linear() << "\n";
  for (const RobotContact& rc : cand.profile.robot)
    for (const PointContact& pc : rc.points_object)
      std::printf("robot pt obj %.3f %.3f %.3f n %.2f %.2f %.2f  world %.3f %.3f %.3f\n",
                  pc.position_m.x(), pc.position_m.y(), pc.position_m.z(), pc.normal.x(),
                  pc.normal.y(), pc.normal.z(), (cand.T_world_object * pc.position_m).x(),
                  (cand.T_world_object * pc.position_m).y(), (cand.T_world_object * pc.position_m).z());
  for (const EnvironmentContact& e : cand.profile.environment) {
    const BoxFace& f = scene.object.faces().at(e.object_face);
    for (const auto& uv : e.region_face_m) {
      const Eigen::Vector3d pw = cand.T_world_object * f.point_m(uv);
      std::printf("env vertex world %.3f %.3f %.3f mu %.2f\n", pw.x(), pw.y(), pw.z(), e.mu);
    }
  }
  const Eigen::Vector3d tp = cand.T_world_object * op.T_object_tool.translation();
  const Eigen::Vector3d fw = cand.T_world_object.linear() * op.T_object_tool.linear() * op.wrench_tool.force_N;
  std::printf("tool at world %.3f %.3f %.3f force world %.2f %.2f %.2f\n", tp.x(), tp.y(), tp.z(),
              fw.x(), fw.y(), fw.z());
  for (PressForce mode : {PressForce::planned, PressForce::limit}) {
    for (double s : {0.0, scale}) {
      CandidatePadSettings pads;
      pads.press_force = mode;
      const OperationCheckResult r =
          check_candidate_operation(scene.object, scene.environment, cand, op, s, pads);
      std::printf("%s scale %.3f: stable %d drift %.3f mm rot %.3f deg speed %.2e\n",
                  mode == PressForce::planned ? "planned" : "limit", s, r.stable, 1e3 * r.drift_m,
                  r.rotation_rad * 180 / M_PI, r.final_speed_mps);
    }
  }
  for (int comp = 0; comp < 3; ++comp) {
    Operation o2 = op;
    for (int i = 0; i < 3; ++i) if (i != comp) o2.wrench_tool.force_N[i] = 0.0;
    CandidatePadSettings pads;
    pads.press_force = PressForce::limit;
    const OperationCheckResult r =
        check_candidate_operation(scene.object, scene.environment, cand, o2, scale, pads);
    std::printf("limit, tool force component %d only: stable %d drift %.3f mm rot %.3f deg\n", comp,
                r.stable, 1e3 * r.drift_m, r.rotation_rad * 180 / M_PI);
  }
  const RobustContactForces rf = robust_contact_forces(scene.object, scene.environment, cand, op, scale,
                                                   scene.settings.stability);
  std::printf("robust: ok %d margin %.3f ref_scale %.3f slack0 %.3f N\n", rf.ok, rf.qp_margin,
              rf.reference_scale, rf.gravity_slack_N);
  for (std::size_t i = 0; i < rf.gravity_only_N.size(); ++i)
    std::printf("  robot %zu P0 %.3f Pref %.3f P(scale) %.3f\n", i, rf.gravity_only_N[i],
                rf.reference_N[i], rf.ok ? rf.press_force_N(i, scale) : -1.0);
  for (double fraction : {0.05, 0.25, 0.5, 0.75, 1.0}) {  // the press (and grasps) at a share of F
    CandidatePadSettings pads;
    pads.press_force = PressForce::limit;
    pads.force_fraction = fraction;
    const OperationCheckResult r =
        check_candidate_operation(scene.object, scene.environment, cand, op, scale, pads);
    std::printf("limit x %.2f: stable %d drift %.3f mm rot %.3f deg\n", fraction, r.stable,
                1e3 * r.drift_m, r.rotation_rad * 180 / M_PI);
  }
  CandidatePadSettings none;
  none.include_robot_contacts = false;
  const OperationCheckResult r0 =
      check_candidate_operation(scene.object, scene.environment, cand, op, 0.0, none);
  std::printf("no robot, scale 0: stable %d drift %.3f mm\n", r0.stable, 1e3 * r0.drift_m);
  return 0;
}

// agreement_bench trace SCENE CAND OP MARGIN: why one pair disagrees, at the scale where the
// corner model's margin is MARGIN (the bench's listing prints it). QP margins under both
// friction models, the simulated verdict with the bench's settings (robust press force), with a
// longer hold (bounded creep or an ongoing loss?) and at lower scales (where the simulation's
// own limit lies, as a share of the QP's).
int trace_pair(int si, std::size_t c, std::size_t k, double target_margin) {
  const OnePair pair = one_pair(si, c, k);
  const Scene& scene = pair.scene;
  const Candidate& cand = pair.sampled.candidates.at(c);
  const Operation& op = scene.task.operations.at(k);
  const double g = scene.environment.gravity_world_m_s2().norm();
  StabilityWorkspace ws;
  StabilityQuery query;
  query.want_margin = true;
  StabilitySettings patch = scene.settings.stability;
  patch.friction_model = FrictionModel::patch;
  const StabilityProblem problem = build_stability_problem(cand.profile, scene.object, g, op);
  const double m_corner = check_stability(problem, scene.settings.stability, ws, query).margin;
  const double m_patch = check_stability(problem, patch, ws, query).margin;
  StabilitySettings twist = scene.settings.stability;
  twist.friction_model = FrictionModel::twist;
  const double m_twist = check_stability(problem, twist, ws, query).margin;
  StabilitySettings pressure = scene.settings.stability;
  pressure.friction_model = FrictionModel::pressure;
  const double m_pressure = check_stability(problem, pressure, ws, query).margin;
  const double scale = m_corner / target_margin;
  // Which contacts the QP's margin rests on: the margin at the scale without each one.
  for (std::size_t e = 0; e < cand.profile.environment.size(); ++e) {
    ContactProfile without = cand.profile;
    without.environment.erase(without.environment.begin() + static_cast<long>(e));
    const double m = check_stability(build_stability_problem(without, scene.object, g, op),
                                     scene.settings.stability, ws, query).margin;
    std::printf("  without environment contact %zu (object face %d, %zu vertices): margin %.3f\n",
                e, cand.profile.environment[e].object_face,
                cand.profile.environment[e].region_face_m.size(), m / scale);
  }
  for (std::size_t r = 0; r < cand.profile.robot.size(); ++r) {
    ContactProfile frictionless = cand.profile;
    frictionless.robot[r].mu = 0.0;
    const double m = check_stability(build_stability_problem(frictionless, scene.object, g, op),
                                     scene.settings.stability, ws, query).margin;
    std::printf("  robot contact %zu with mu 0: margin %.3f\n", r, m / scale);
  }
  // Each alternative friction model on the robot pads alone / the environment's regions alone
  // (the other patches keep the corner model): which patches its margin change comes from.
  for (FrictionModel model :
       {FrictionModel::patch, FrictionModel::twist, FrictionModel::pressure}) {
    StabilitySettings alt = scene.settings.stability;
    alt.friction_model = model;
    for (const bool robot_pads : {true, false}) {
      StabilityProblem only = problem;
      for (PointContact& pc : only.contacts)
        if (pc.max_normal_force_N.has_value() != robot_pads) pc.patch = -1;
      std::printf("  %s model on the %s only: margin %.3f\n", std::string(to_string(model)).c_str(),
                  robot_pads ? "robot pads" : "environment regions",
                  check_stability(only, alt, ws, query).margin / scale);
    }
  }
  if (std::getenv("HOLDFAST_TRACE_QP_ONLY") != nullptr) return 0;
  std::printf("%s cand %zu op %zu (%s) scale %.4f: margin corners %.3f patch %.3f twist %.3f "
              "pressure %.3f at the scale\n",
              kScenes[si], c, k, robot_summary(cand).c_str(), scale, m_corner / scale,
              m_patch / scale, m_twist / scale, m_pressure / scale);
  auto run = [&](double s, double hold_s, const char* what) {
    OperationCheckSettings check;
    check.hold_s = hold_s;
    CandidatePadSettings pads;
    IntegratorSettings integrator;
    // Knobs for the investigation: contact stiffness x factor, friction transition speed.
    if (const char* v = std::getenv("HOLDFAST_TRACE_K_FACTOR")) {
      const PhysicsScene base = physics_scene_from_candidate(scene.object, scene.environment, cand);
      pads.contact.stiffness_N_per_m3 = std::atof(v) * resolve_contact(base).stiffness_N_per_m3;
    }
    if (const char* v = std::getenv("HOLDFAST_TRACE_PAD_PEN")) pads.pad_penetration_m = std::atof(v);
    if (const char* v = std::getenv("HOLDFAST_BENCH_GRIPPER_KP")) pads.gripper_kp_N_per_m = std::atof(v);
    if (std::getenv("HOLDFAST_TRACE_HELD") != nullptr) pads.grasp_force = GraspForce::held;
    if (const char* v = std::getenv("HOLDFAST_TRACE_VT")) {
      pads.contact.transition_speed_mps = std::atof(v);
      integrator.absolute_tolerance_u = std::min(integrator.absolute_tolerance_u,
                                                 pads.contact.transition_speed_mps / 100.0);
    }
    const OperationCheckResult r = check_candidate_operation(
        scene.object, scene.environment, cand, op, s, pads, check, integrator,
        scene.settings.stability);
    std::printf("  %-22s scale x %.2f hold %.1f s: stable %d drift %8.3f mm rot %7.3f deg "
                "speed %.2e steps %ld wall %.2f s %s\n",
                what, s / scale, hold_s, r.stable, 1e3 * r.drift_m, r.rotation_rad * 180 / M_PI,
                r.final_speed_mps, r.counts.steps, r.counts.wall_time_s,
                r.status == SimulationStatus::Completed ? "" : r.message.c_str());
    return r;
  };
  run(scale, 0.5, "as in the bench");
  if (std::getenv("HOLDFAST_TRACE_SHORT") != nullptr) return 0;
  run(scale, 1.5, "hold 3x");
  for (double f : {0.9, 0.8, 0.6, 0.4}) run(f * scale, 0.5, "lower scale");
  return 0;
}

// agreement_bench forces SCENE CAND OP MARGIN T: the simulated contact forces at time T (s) of
// the check (limit press forces, grasps commanded, the operation ramped as check_operation
// does), beside the QP's min-norm distribution at the same scale (summed per environment
// contact / robot pad).
int forces_pair(int si, std::size_t c, std::size_t k, double target_margin, double t_s) {
  const OnePair pair = one_pair(si, c, k);
  const Scene& scene = pair.scene;
  const Candidate& cand = pair.sampled.candidates.at(c);
  const Operation& op = scene.task.operations.at(k);
  const double g = scene.environment.gravity_world_m_s2().norm();
  StabilityQuery query;
  query.want_margin = true;
  const double m1 = check_stability(build_stability_problem(cand.profile, scene.object, g, op),
                                    scene.settings.stability, query).margin;
  const double scale = m1 / target_margin;
  Operation scaled = op;
  scaled.wrench_tool.force_N *= scale;
  scaled.wrench_tool.torque_Nm *= scale;
  StabilityQuery fq;
  fq.want_forces = true;
  const StabilityResult q = check_stability(
      build_stability_problem(cand.profile, scene.object, g, scaled), scene.settings.stability, fq);
  std::printf("scale %.4f, QP %s; min-norm forces (world):\n", scale, to_string(q.status));
  const Eigen::Matrix3d R = cand.T_world_object.linear();
  std::size_t i = 0;
  for (std::size_t e = 0; e < cand.profile.environment.size(); ++e)
    for (std::size_t v = 0; v < cand.profile.environment[e].region_face_m.size(); ++v, ++i) {
      const Eigen::Vector3d p = cand.T_world_object *
          scene.object.faces().at(cand.profile.environment[e].object_face).point_m(
              cand.profile.environment[e].region_face_m[v]);
      const Eigen::Vector3d f = q.forces.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(R * q.forces[i]);
      std::printf("  env %zu at %.3f %.3f %.3f: %.3f %.3f %.3f\n", e, p.x(), p.y(), p.z(), f.x(), f.y(), f.z());
    }
  for (const RobotContact& rc : cand.profile.robot)
    for (const PointContact& pc : rc.points_object) {
      const Eigen::Vector3d p = cand.T_world_object * pc.position_m;
      const Eigen::Vector3d f = q.forces.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(R * q.forces[i]);
      ++i;
      std::printf("  robot at %.3f %.3f %.3f: %.3f %.3f %.3f\n", p.x(), p.y(), p.z(), f.x(), f.y(), f.z());
    }
  CandidatePadSettings pads;
  pads.press_force = PressForce::limit;
  const OperationCheckSettings check;
  // The ramp up and hold of check_operation (the simulation stops before the ramp down).
  auto lambda_at = [check](double t) {
    const double t_up = check.settle_s, t_hold = t_up + check.ramp_up_s;
    return t < t_up ? 0.0 : t < t_hold ? (t - t_up) / check.ramp_up_s : 1.0;
  };
  // Grasps commanded as check_candidate_operation does (GraspForce::robust).
  const RobustContactForces commanded =
      robust_contact_forces(scene.object, scene.environment, cand, op, scale);
  std::vector<std::function<Eigen::Vector3d(double)>> grasp_forces;
  if (commanded.ok) {
    grasp_forces = commanded_forces(cand, false, true, commanded,
                                    [commanded, lambda_at, scale](double t, double& sigma) {
                                      sigma = lambda_at(t) * scale;
                                      return &commanded;
                                    })
                       .grasp_world_N;
  }
  PhysicsScene ps =
      physics_scene_from_candidate(scene.object, scene.environment, cand, pads, {}, grasp_forces);
  ExternalLoad load;
  load.T_object_tool = op.T_object_tool;
  load.wrench_tool = [=](double t) {
    Wrench w;
    w.force_N = lambda_at(t) * scaled.wrench_tool.force_N;
    w.torque_Nm = lambda_at(t) * scaled.wrench_tool.torque_Nm;
    return w;
  };
  ps.loads.push_back(load);
  const SimulationResult sim = simulate(ps, IntegratorSettings{}, t_s);
  const Pose& T = sim.final_sample().T_world_object;
  std::printf("simulated to %.3f s (%s): drift %.3f mm rot %.3f deg\n", t_s,
              sim.status == SimulationStatus::Completed ? "completed" : sim.message.c_str(),
              1e3 * (T.translation() - cand.T_world_object.translation()).norm(),
              rotation_angle_between(cand.T_world_object, T) * 180 / M_PI);
  for (const ContactSummary& cs : sim.final_contacts) {
    if (!cs.touching) continue;
    std::printf("  %-24s force %.3f %.3f %.3f (normal %.3f friction %.3f area %.2e pen %.2e slip %.1e)\n",
                cs.other.c_str(), cs.force_on_object_world_N.x(), cs.force_on_object_world_N.y(),
                cs.force_on_object_world_N.z(), cs.normal_force_N, cs.friction_force_N, cs.area_m2,
                cs.max_penetration_m, cs.max_slip_speed_mps);
  }
  return 0;
}

const char* mode_name(PressForce mode) {
  switch (mode) {
    case PressForce::robust: return "robust";
    case PressForce::planned: return "planned";
    case PressForce::limit: return "limit";
  }
  return "?";
}

// agreement_bench verify PLAN SCENE: operations of a plan, limit vs robust press force.
int verify_modes(const std::string& plan_path, const std::string& scene_path) {
  const Plan plan = read_plan_file(plan_path);
  const Scene scene = load_scene(scene_path);
  const RobotModel robot = load_urdf_file(scene.urdf_path.string());
  for (const PlanSegment& seg : plan.segments) {
    const Candidate& cand = plan.configurations.at(static_cast<std::size_t>(seg.configuration)).q;
    for (int k = seg.first_operation; k <= seg.last_operation; ++k) {
      const RobustContactForces f = robust_contact_forces(
          scene.object, scene.environment, cand, plan.operations.at(static_cast<std::size_t>(k)),
          1.0, scene.settings.stability);
      std::printf("config %d op %2d %s: ok %d margin %.3f ref_scale %.3f slack0 %.3f N", seg.configuration, k,
                  robot_summary(cand).c_str(), f.ok, f.qp_margin, f.reference_scale, f.gravity_slack_N);
      for (std::size_t c = 0; c < f.gravity_only_N.size(); ++c)
        std::printf("  [%zu] P0 %.3f Pref %.3f P(1) %.3f", c, f.gravity_only_N[c], f.reference_N[c],
                    f.ok ? f.press_force_N(c, 1.0) : -1.0);
      std::printf("\n");
    }
  }
  if (const char* only = std::getenv("HOLDFAST_BENCH_GEOMETRY")) {  // configuration index
    const Candidate& cand = plan.configurations.at(std::strtoul(only, nullptr, 10)).q;
    for (const EnvironmentContact& e : cand.profile.environment) {
      const BoxFace& f = scene.object.faces().at(e.object_face);
      for (const auto& uv : e.region_face_m) {
        const Eigen::Vector3d pw = cand.T_world_object * f.point_m(uv);
        std::printf("env vertex world %.3f %.3f %.3f\n", pw.x(), pw.y(), pw.z());
      }
    }
    for (const RobotContact& rc : cand.profile.robot)
      for (const PointContact& pc : rc.points_object) {
        const Eigen::Vector3d pw = cand.T_world_object * pc.position_m;
        std::printf("robot point world %.3f %.3f %.3f\n", pw.x(), pw.y(), pw.z());
      }
    for (const Operation& op : plan.operations) {
      const Eigen::Vector3d tp = cand.T_world_object * op.T_object_tool.translation();
      const Eigen::Vector3d fw =
          cand.T_world_object.linear() * op.T_object_tool.linear() * op.wrench_tool.force_N;
      std::printf("%s at world %.3f %.3f %.3f force world %.2f %.2f %.2f\n", op.label.c_str(),
                  tp.x(), tp.y(), tp.z(), fw.x(), fw.y(), fw.z());
    }
  }
  if (std::getenv("HOLDFAST_BENCH_FORCES_ONLY") != nullptr) return 0;
  if (std::getenv("HOLDFAST_BENCH_MOTIONS") != nullptr) {  // every motion step's cost (default pads)
    PlanVerifySettings settings;
    if (const char* v = std::getenv("HOLDFAST_BENCH_PAD_PEN")) settings.pads.pad_penetration_m = std::atof(v);
    const PlanVerifyReport report = verify_plan(plan, scene, robot, settings);
    for (const MotionVerdict& v : report.motions)
      std::printf("  trajectory %d step %2d %-8s %s drift %10.3f mm: %8ld rhs %7ld steps %6.2f s wall\n",
                  v.trajectory, v.step, to_string(v.kind), v.stable ? "stable  " : "UNSTABLE",
                  1e3 * v.drift_m, v.counts.rhs_evaluations, v.counts.steps, v.counts.wall_time_s);
    std::printf("# wall %.2f s\n", report.wall_s);
    return 0;
  }
  // Optional knobs for investigating one configuration: HOLDFAST_BENCH_CONFIG (keep only its
  // segments), HOLDFAST_BENCH_SCALE (force_scale), HOLDFAST_BENCH_FRACTION (force_fraction).
  Plan subset = plan;
  if (const char* only = std::getenv("HOLDFAST_BENCH_CONFIG")) {
    subset.segments.clear();
    for (const PlanSegment& seg : plan.segments)
      if (seg.configuration == std::atoi(only)) subset.segments.push_back(seg);
  }
  for (PressForce mode : {PressForce::limit, PressForce::robust}) {
    PlanVerifySettings settings;
    settings.replay_trajectories = false;
    settings.pads.press_force = mode;
    if (const char* v = std::getenv("HOLDFAST_BENCH_SCALE")) settings.force_scale = std::atof(v);
    if (const char* v = std::getenv("HOLDFAST_BENCH_FRACTION")) settings.pads.force_fraction = std::atof(v);
    // HOLDFAST_BENCH_PAD_PEN: CandidatePadSettings::pad_penetration_m (0: the scene's k, before).
    if (const char* v = std::getenv("HOLDFAST_BENCH_PAD_PEN")) settings.pads.pad_penetration_m = std::atof(v);
    const PlanVerifyReport report = verify_plan(subset, scene, robot, settings);
    int unstable = 0;
    for (const OperationVerdict& v : report.operations) unstable += !v.stable;
    std::printf("# press force %s: %d of %zu operations unstable (wall %.1f s)\n", mode_name(mode),
                unstable, report.operations.size(), report.wall_s);
    for (const OperationVerdict& v : report.operations)
      std::printf("  config %d op %2d margin %6.3f drift %8.3f mm rot %7.3f deg %s\n",
                  v.configuration, v.operation, v.planned_margin, 1e3 * v.drift_m,
                  v.rotation_rad * 180.0 / M_PI, v.stable ? "stable" : "UNSTABLE");
  }
  return 0;
}

int run(int raw_argc, char** raw_argv) {
  // `patch`, `twist` and `pressure` (issue 10) are flags anywhere on the line, each naming a model
  // judged beside the corner model; the rest stay positional.
  std::vector<FrictionModel> extra_models;
  std::vector<char*> args;
  bool grasps_held = false;  // `held`: GraspForce::held (the grasp model before 2026-12-24)
  for (int i = 0; i < raw_argc; ++i) {
    if (i > 0 && std::string(raw_argv[i]) == "held") {
      grasps_held = true;
      continue;
    }
    const std::optional<FrictionModel> named =
        i > 0 ? friction_model_from_string(raw_argv[i]) : std::nullopt;
    if (named && *named != FrictionModel::corners) {
      if (std::find(extra_models.begin(), extra_models.end(), *named) == extra_models.end())
        extra_models.push_back(*named);
    } else {
      args.push_back(raw_argv[i]);
    }
  }
  const int argc = static_cast<int>(args.size());
  char** argv = args.data();
  std::vector<StabilitySettings> extra_settings;  // the scene's, with each extra model; per scene
  if (argc > 3 && std::string(argv[1]) == "verify") return verify_modes(argv[2], argv[3]);
  if (argc > 6 && std::string(argv[1]) == "forces")
    return forces_pair(scene_index(argv[2]), std::strtoul(argv[3], nullptr, 10),
                       std::strtoul(argv[4], nullptr, 10), std::atof(argv[5]), std::atof(argv[6]));
  if (argc > 5 && std::string(argv[1]) == "trace")
    return trace_pair(scene_index(argv[2]), std::strtoul(argv[3], nullptr, 10),
                      std::strtoul(argv[4], nullptr, 10), std::atof(argv[5]));
  if (argc > 5 && std::string(argv[1]) == "debug")
    return debug_pair(scene_index(argv[2]), std::strtoul(argv[3], nullptr, 10),
                      std::strtoul(argv[4], nullptr, 10), std::atof(argv[5]));
  const int per_cell = argc > 1 ? std::atoi(argv[1]) : 10;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 7;
  CandidatePadSettings pads;
  const std::string mode_arg = argc > 3 ? argv[3] : "robust";
  std::vector<PressForce> modes;
  if (mode_arg == "compare") modes = {PressForce::limit, PressForce::robust};
  else if (mode_arg == "planned") modes = {PressForce::planned};
  else if (mode_arg == "limit") modes = {PressForce::limit};
  else modes = {PressForce::robust};
  if (argc > 4) pads.pad_face_m = std::atof(argv[4]);
  // "uncapped": the grasp model before the cap (candidate_check.hpp, cap_grasp_at_limit).
  if (argc > 5 && std::string(argv[5]) == "uncapped") pads.cap_grasp_at_limit = false;
  // HOLDFAST_BENCH_PAD_PEN: CandidatePadSettings::pad_penetration_m (0: every pad with the
  // scene's contact stiffness, the model before 2026-12-22).
  if (const char* v = std::getenv("HOLDFAST_BENCH_PAD_PEN")) pads.pad_penetration_m = std::atof(v);
  // HOLDFAST_BENCH_VT: the checks' friction transition speed (default candidate_check_contact():
  // 1e-5 m/s; the integrator's velocity tolerance, 1e-7, must stay <= vt / 100).
  if (const char* v = std::getenv("HOLDFAST_BENCH_VT")) pads.contact.transition_speed_mps = std::atof(v);
  // HOLDFAST_BENCH_GRIPPER_KP: CandidatePadSettings::gripper_kp_N_per_m (a commanded grasp's
  // position hold).
  if (const char* v = std::getenv("HOLDFAST_BENCH_GRIPPER_KP")) pads.gripper_kp_N_per_m = std::atof(v);
  if (grasps_held) pads.grasp_force = GraspForce::held;
  std::printf("# check: vt %.1e m/s, pad penetration %.1e m, grasps %s (gripper hold %.0f N/m)\n",
              pads.contact.transition_speed_mps, pads.pad_penetration_m,
              grasps_held ? "held" : "commanded", pads.gripper_kp_N_per_m);
  std::mt19937_64 rng(seed);
  std::vector<std::vector<PairResult>> results_by_mode(modes.size());
  long infinite_margin = 0, nonpositive_margin = 0, pool_total = 0;

  for (int si = 0; si < 4; ++si) {
    const std::string name = kScenes[si];
    const Scene scene = corner_scene(name);
    const RobotModel robot = load_urdf_file(scene.urdf_path.string());
    CandidateSamplerSettings ss;
    ss.resolution = SamplerResolution::coarse;
    ss.seed = 1;
    ss.threads = 2;
    const auto t0 = std::chrono::steady_clock::now();
    const SampledCandidates sampled =
        sample_candidates({scene.object, scene.environment, scene.task, &robot}, ss);
    const double sample_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // QP margins of every accessible (candidate, operation) pair at scale 1.
    const double g = scene.environment.gravity_world_m_s2().norm();
    StabilityWorkspace ws;
    StabilityQuery query;
    query.want_margin = true;
    std::vector<PoolEntry> pool;
    for (std::size_t c = 0; c < sampled.candidates.size(); ++c) {
      for (std::size_t k = 0; k < scene.task.operations.size(); ++k) {
        if (!sampled.access[c].test(k)) continue;
        const StabilityProblem problem = build_stability_problem(
            sampled.candidates[c].profile, scene.object, g, scene.task.operations[k]);
        const StabilityResult r = check_stability(problem, scene.settings.stability, ws, query);
        if (std::isinf(r.margin) && r.margin > 0) {
          ++infinite_margin;
        } else if (std::isfinite(r.margin) && r.margin > 0.0) {
          pool.push_back({c, k, r.margin});
        } else {
          ++nonpositive_margin;
        }
      }
    }
    pool_total += static_cast<long>(pool.size());
    std::printf("# %s: %zu candidates (coarse, sampled in %.1f s), %zu pairs with finite margin\n",
                name.c_str(), sampled.candidates.size(), sample_s, pool.size());
    extra_settings.assign(extra_models.size(), scene.settings.stability);
    for (std::size_t x = 0; x < extra_models.size(); ++x)
      extra_settings[x].friction_model = extra_models[x];
    if (!extra_models.empty() && si == 0 && sampled.candidates.size() > 47 &&
        scene.task.operations.size() > 4) {
      // Issue 10's case: rectangle_cut candidate 47, operation 4 (a 0.17 x 0.40 m strip, one
      // left press).
      const StabilityProblem problem = build_stability_problem(
          sampled.candidates[47].profile, scene.object, g, scene.task.operations[4]);
      std::printf("# issue 10 case %s candidate 47 op 4 (%s, accessible %d): margin corners %.4f",
                  name.c_str(), robot_summary(sampled.candidates[47]).c_str(),
                  static_cast<int>(sampled.access[47].test(4)),
                  check_stability(problem, scene.settings.stability, ws, query).margin);
      for (const StabilitySettings& x : extra_settings)
        std::printf(", %s %.4f", std::string(to_string(x.friction_model)).c_str(),
                    check_stability(problem, x, ws, query).margin);
      std::printf("\n");
    }
    std::fflush(stdout);
    if (pool.empty()) continue;

    std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
    for (int st = 0; st < 5; ++st) {
      std::uniform_real_distribution<double> target(kStrata[st].lo, kStrata[st].hi);
      for (int j = 0; j < per_cell; ++j) {
        const PoolEntry e = pool[pick(rng)];
        PairResult r;
        r.scene = si;
        r.stratum = st;
        r.candidate = e.candidate;
        r.operation = e.operation;
        r.margin_applied = target(rng);
        r.scale = e.margin / r.margin_applied;
        r.qp_stable = r.margin_applied >= 1.0;
        const Candidate& cand = sampled.candidates[e.candidate];
        const Operation& op = scene.task.operations[e.operation];
        {
          Operation scaled = op;
          scaled.wrench_tool.force_N *= r.scale;
          scaled.wrench_tool.torque_Nm *= r.scale;
          const StabilityResult q = check_stability(
              build_stability_problem(cand.profile, scene.object, g, scaled),
              scene.settings.stability, ws);
          r.qp_status_stable = q.stable();
        }
        for (const StabilitySettings& x : extra_settings) {
          const StabilityResult q = check_stability(
              build_stability_problem(cand.profile, scene.object, g, op), x, ws, query);
          r.margin_extra_applied.push_back(
              std::isnan(q.margin) ? -std::numeric_limits<double>::infinity() : q.margin / r.scale);
          Operation scaled = op;
          scaled.wrench_tool.force_N *= r.scale;
          scaled.wrench_tool.torque_Nm *= r.scale;
          r.qp_extra_status_stable.push_back(
              check_stability(build_stability_problem(cand.profile, scene.object, g, scaled), x, ws)
                  .stable());
        }
        r.margin_corner_applied = r.margin_applied;
        r.robot = robot_summary(cand);
        for (std::size_t m = 0; m < modes.size(); ++m) {
          pads.press_force = modes[m];
          const auto w0 = std::chrono::steady_clock::now();
          r.sim = check_candidate_operation(scene.object, scene.environment, cand, op, r.scale,
                                            pads, {}, {}, scene.settings.stability);
          r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
          r.sim_stable = r.sim.stable;
          results_by_mode[m].push_back(r);
        }
      }
    }
  }

  for (std::size_t m = 0; m < modes.size(); ++m) {
  // model 0: the corner model; 1 .. K: the extra models on the same pairs and simulations;
  // K + 1: stable only when every model says so (margin = the smallest).
  const int extra = static_cast<int>(extra_models.size());
  for (int model = 0; model < (extra > 0 ? extra + 2 : 1); ++model) {
  std::vector<PairResult> rejudged;
  std::string model_name = "corners";
  if (model >= 1) {
    const bool all = model == extra + 1;
    model_name = all ? "min(corners" : std::string(to_string(extra_models[model - 1]));
    for (int x = 0; all && x < extra; ++x)
      model_name += ", " + std::string(to_string(extra_models[x]));
    if (all) model_name += ")";
    rejudged = results_by_mode[m];
    for (PairResult& r : rejudged) {
      if (all) {
        for (int x = 0; x < extra; ++x) {
          r.margin_applied = std::min(r.margin_applied, r.margin_extra_applied[x]);
          r.qp_status_stable = r.qp_status_stable && r.qp_extra_status_stable[x];
        }
      } else {
        r.margin_applied = r.margin_extra_applied[model - 1];
        r.qp_status_stable = r.qp_extra_status_stable[model - 1];
      }
      r.qp_stable = r.margin_applied >= 1.0;
    }
  }
  const std::vector<PairResult>& results = model >= 1 ? rejudged : results_by_mode[m];
  pads.press_force = modes[m];
  std::printf("\n# QP friction model: %s%s\n", model_name.c_str(),
              model >= 1 ? " (same pairs, same simulations; margins and |margin-1| of this model)" : "");
  std::printf("\n# grasp pads %s at the force limit\n", pads.cap_grasp_at_limit ? "capped" : "NOT capped");
  std::printf("\n# %zu pairs (pad face %.3f m, press force: %s; seed %llu; pool %ld finite-margin pairs, %ld with infinite margin and "
              "%ld with no positive scale left out)\n",
              results.size(), pads.pad_face_m, mode_name(pads.press_force),
              static_cast<unsigned long long>(seed), pool_total, infinite_margin,
              nonpositive_margin);
  std::printf("%-22s %5s %7s %7s %7s %7s %11s %10s\n", "group", "pairs", "QP-st", "sim-st",
              "QPs/simU", "QPu/simS", "agreement", "wall/pair s");
  std::vector<const PairResult*> all, far, near;
  for (const PairResult& r : results) {
    all.push_back(&r);
    (std::abs(r.margin_applied - 1.0) > 0.1 ? far : near).push_back(&r);
  }
  for (int st = 0; st < 5; ++st) {
    std::vector<const PairResult*> rows;
    for (const PairResult& r : results)
      if (r.stratum == st) rows.push_back(&r);
    // (The strata are drawn by the corner model's margin, in every model's tables.)
    print_row((std::string(model >= 1 ? "corner m " : "margin ") + kStrata[st].name).c_str(), rows);
  }
  for (int si = 0; si < 4; ++si) {
    std::vector<const PairResult*> rows;
    for (const PairResult& r : results)
      if (r.scene == si) rows.push_back(&r);
    print_row(kScenes[si], rows);
  }
  for (const char* kind : {"none", "grasp only", "press only", "grasp+press"}) {
    std::vector<const PairResult*> rows;
    for (const PairResult& r : results) {
      const bool g = r.robot.find("grasp") != std::string::npos;
      const bool p = r.robot.find("press") != std::string::npos;
      const std::string k = g && p ? "grasp+press" : g ? "grasp only" : p ? "press only" : "none";
      if (k == kind) rows.push_back(&r);
    }
    print_row((std::string("robot: ") + kind).c_str(), rows);
  }
  print_row("|margin-1| > 0.1", far);
  print_row("|margin-1| <= 0.1", near);
  print_row("all", all);

  int status_mismatch = 0;
  for (const PairResult& r : results) status_mismatch += r.qp_status_stable != r.qp_stable;
  std::printf("\nQP status at the applied scale differs from (margin >= 1) in %d pairs\n",
              status_mismatch);
  std::printf("\n# disagreements\n%-15s %5s %4s %-14s %7s %7s %7s %9s %8s %9s %s\n", "scene", "cand",
              "op", "robot", "margin", "m_corn", "scale", "drift_mm", "rot_deg", "speed", "sim status");
  for (const PairResult& r : results) {
    if (r.qp_stable == r.sim_stable) continue;
    std::printf("%-15s %5zu %4zu %-14s %7.3f %7.3f %7.3f %9.3f %8.3f %9.2e %s\n", kScenes[r.scene],
                r.candidate, r.operation, r.robot.c_str(), r.margin_applied,
                r.margin_corner_applied, r.scale,
                1e3 * r.sim.drift_m, r.sim.rotation_rad * 180.0 / M_PI, r.sim.final_speed_mps,
                r.sim.status == SimulationStatus::Completed ? "completed" : r.sim.message.c_str());
  }
  }  // models
  }  // modes
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agreement_bench: %s\n", e.what());
    return 2;
  }
}
