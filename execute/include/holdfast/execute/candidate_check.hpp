#pragma once
// The execution check on one sampled candidate (issue 10, "Measured agreement"): the candidate's
// object pose on the environment's structures, its robot contacts as finger pads, and one task
// operation (scaled by a factor) through check_operation (settle, ramp, hold, ramp down, drift).
//
// How a robot contact is modelled (no Baxter arm: the pads stand in for the fingers):
//  - Every pad of a RobotContact becomes one pad box on a slider along its inward normal, fixed
//    laterally to the ground (the arm taken as rigid), so its friction is that of a fixed
//    fingertip. A pad is a limit group of the contact's points (a grasp pad: its patch's four
//    corners; the box's contact face is that patch, so the simulated pressure has the moment and
//    torsional capacity of the QP's corners under their shared bound) or an ungrouped point (a
//    press: a small square face pad_face_m x pad_face_m, close to the QP's point).
//  - Both kinds push with the commanded force F = force_fraction * max_normal_force_N along the
//    slider (the pads start at the equilibrium penetration F / (k A), so there is no impact).
//  - press (one pad): force-controlled, kp = 0: it pushes with its commanded force whatever the
//    object does (a retreating object is followed, a pushing object pushes the pad back). In
//    check_candidate_operation the commanded press force is by default QP-derived
//    (PressForce::robust, see below; PressForce::limit pushes with F throughout, the default
//    before).
//    PressForce::planned uses instead the press point's normal force in the QP's min-norm distribution
//    (Eq. 2a) under gravity alone (f0) and under the applied operation (f1; when the QP is
//    unstable there, at 0.999 x its margin instead), interpolated f0 + lambda (f1 - f0) with the
//    operation's ramp fraction lambda(t). The feasible (scale, forces) set is convex, so every
//    intermediate commanded force is feasible for the intermediate load (falls back to F when
//    the QP has no distribution). Measured: the min-norm press sits ON the tipping boundary
//    (no robustness), so it agrees worse than the limit (bench/agreement_bench.cpp).
//  - PressForce::robust (the default; robust_contact_forces below): a commanded press force
//    feasible with slack, derived from the QP. The set of feasible (s, h) (scale of the
//    operation, distribution) is convex. Take h0, feasible under gravity alone (s = 0), and
//    h*, the margin LP's optimum (s = s*, the margin). Then
//        h(sigma) = h0 + sigma (h* - h0) / s*   is feasible for sigma x the operation,
//    sigma in [0, s*]; the press is commanded the normal force of h(sigma(t)), sigma(t) the
//    ramp fraction times the applied scale (clamped at s*); during settling and after the ramp
//    down it pushes with h0's force (a plain lever: other contacts only react to it). At the applied scale s < s* the commanded point is
//    (1 - s/s*) h0 + (s/s*) h*: a convex combination with weight on the interior point h0, so it
//    keeps slack to every face (tipping, sliding, bound) that grows as s/s* falls, where the
//    min-norm force sits on a face at any s and the limit force can be beyond one. h0 is the
//    most-interior gravity-only distribution (StabilityQuery::want_interior_forces: max of the
//    smallest generator weight and bound slack), the same for every operation of the
//    configuration. margin = +infinity: h* is replaced by the most-interior distribution at
//    max(scale, 1) x the operation. Falls back to the limit F when gravity alone is not held or
//    the margin is negative / NaN.
//  - grasp (two pads pinching): each pad also has a stiff PD (grasp_kp) holding it where it
//    started, i.e. a parallel gripper whose coupled fingers squeeze with F and whose body is held
//    by the arm: the sum of the two normal forces stays 2 F, an axial load shifts F + f/2 and
//    F - f/2 between them. Each pad's drive is capped at the contact's max_normal_force_N
//    (cap_grasp_at_limit): a finger cannot push harder than the gripper's force limit. Without
//    the cap the PD spring pushed F + kp x without bound once the far pad had unloaded, a rigid
//    clamp: measured, grasp-only candidates then held 2x their QP margin (e.g. rectangle_cut
//    candidate 114, a grasp resisting tipping about a table edge; the QP bounds each grasp point
//    by max_normal_force_N). With the cap the axial capacity is the QP's: F.
//  - commanded grasp (GraspForce::robust, the default in check_candidate_operation and for
//    verify_plan's operations): the two pads' sliders ride on a gripper body that translates
//    (its orientation held rigidly), held where it started by an impedance of
//    gripper_kp_N_per_m and pushing with the grasp's net force in the same convex combination
//    h(sigma) as a robust press (the sum of the grasp's point forces; h0's between and before
//    operations). Why: the QP may hold an object by a squeeze of the grasp against a support
//    (e.g. a board pushed sideways by the pads' friction into a side face whose friction then
//    carries it, wave_cut candidate 62 op 7), a force internal to the object that a purely
//    position-held gripper never makes. That pair's simulated limit, as the QP margin at the
//    applied load: held between 2.0 (fails) and 2.5 (holds); commanded with a hold of 2e4 N/m
//    between 1.22 and 1.3; of 2e3 N/m between 1.0 and 1.1. The hold's stiffness (2e4 N/m, a
//    20 N/mm arm impedance) is the compromise measured on the agreement bench and the example
//    plans: at 2e3 N/m the pair agreement was best but a gripper that soft made six operations
//    of the example plans unstable (four of stool_on_stand's, QP margins 1.43-2.86, drifting
//    2.5-19 mm; two of the stool's), the commanded force being one distribution among many the
//    contacts could take (bench/agreement_bench.cpp; README).
//    Falls back to the held grasp when the QP gives no distribution (as presses fall back to
//    the limit).
// Pad stiffness: the QP is rigid-body statics (paper Sec. IV-A); the penalty contact stands in
// for rigidity with a k sized so the object's weight on its largest face sinks 10 nm
// (shared/notes/simbody-contact.md). With that one k a pad at its 20 N limit sank 29 um (grasp
// pad) to 0.46 mm (press), and grasp-held boards tilted past the 1 degree tolerance with no slip
// (bounded; stable at 10x the stiffness). So each pad's k is sized for its own force limit:
// pad_penetration_m = 1 um. (It was 5 um, "the same verdicts at 1 um" with vt = 1e-4; with
// vt = 1e-5 it is not converged there: a rigid QP pad takes its full moment at zero rotation, a
// compliant one only once the object has tilted against it far enough to shift its pressure to
// an edge, and wave_cut candidate 59 op 1 (a grasp at a board's corner) turned 0.83 degrees and
// drifted 4.27 / 2.17 / 1.27 / 0.76 mm at 5 / 2 / 1 / 0.5 um, bounded. The bench at 1 um and
// vt = 1e-5 ran in 4 min against 7 at 5 um.)
// Relation to the QP: the QP lets each robot point's normal force be ANY value in
// [0, max_normal_force_N]; a grasp in simulation squeezes with F (= the limit by default). The
// squeeze is internal, so the friction capacity 2 mu F equals the QP's largest; axially the
// capped pads hold up to F, as the QP. A press at
// the limit always pushes with F where the QP may choose less: a press whose full force would
// tip the object (e.g. on an overhang beyond the edge) is stable in the QP and fails in
// simulation (PressForce::limit); PressForce::robust commands a force the QP holds.
// Only the press's NORMAL force is commanded: its friction, the grasps and the environment react
// as the simulation's contact law decides, which need not be the distribution h(sigma) (the
// QP's environment corner forces are free, the simulated pressure is not). Friction: the QP uses an inscribed pyramid of
// StabilitySettings::friction_edges edges (cos(pi/k) of the cone), the simulation the full
// Coulomb cone with mu = min(mu of the two surfaces); pads get the contact's mu.

#include <functional>
#include <limits>
#include <vector>

#include <holdfast/execute/operation_check.hpp>
#include <holdfast/execute/physics_scene.hpp>
#include <holdfast/execute/simulation.hpp>
#include <holdfast/model/environment.hpp>
#include <holdfast/model/object.hpp>
#include <holdfast/model/task.hpp>
#include <holdfast/plan/candidate.hpp>
#include <holdfast/plan/stability.hpp>

namespace holdfast {

/// How a grasp's gripper acts besides its squeeze (see "commanded grasp" above).
enum class GraspForce {
  robust,  ///< on a gripper body pushing with the grasp's net force in h(sigma): the default
  held,    ///< position-held only: the pads fixed laterally to the ground (the model before)
};

enum class PressForce {
  robust,   ///< h0 -> margin-LP optimum along the ramp (see above): the default
  planned,  ///< the QP's min-norm press force, following the operation's ramp (see above)
  limit,    ///< force_fraction * max_normal_force_N throughout
};

/// The contact law of the operation checks: ContactSettings' defaults with the friction
/// transition speed vt = 1e-5 m/s instead of 1e-4. The QP is rigid Coulomb statics (no slip
/// below mu N); the regularized friction slips at about vt (1 - sqrt(1 - f / (mu N))) under any
/// tangential load f, and a board held by contacts near a pivot turns that creep into mm of
/// drift at its far end. With vt = 1e-4 the verdict was not converged in vt (wave_cut candidate
/// 55 op 16: 2.9 mm at 1e-4, 1.04 / 0.82 / 0.76 mm at 1e-5 / 3e-6 / 1e-6, bench/agreement_bench
/// trace with HOLDFAST_TRACE_VT). IntegratorSettings::absolute_tolerance_u (1e-7) is still
/// <= vt / 100.
inline ContactSettings candidate_check_contact() {
  ContactSettings c;
  c.transition_speed_mps = 1e-5;
  return c;
}

struct CandidatePadSettings {
  double pad_face_m = 0.006;       ///< edge of the square contact face
  double pad_thickness_m = 0.006;  ///< along the slider
  double pad_mass_kg = 0.02;
  /// Commanded push of every pad as a share of the contact's max_normal_force_N, in (0, 1].
  double force_fraction = 1.0;
  double grasp_kp_N_per_m = 2e5;   ///< position hold of grasp pads (drift f / kp)
  double grasp_kd_N_s_per_m = 200.0;
  double press_kd_N_s_per_m = 20.0;
  /// mu_dynamic / mu_static of every surface (1: plain Coulomb, the QP's law).
  double dynamic_over_static = 1.0;
  /// false: the candidate's robot contacts are left out (the object on the environment only).
  bool include_robot_contacts = true;
  /// Used by check_candidate_operation (and by verify_plan for operations).
  PressForce press_force = PressForce::robust;
  /// Used by check_candidate_operation (and by verify_plan for operations).
  GraspForce grasp_force = GraspForce::robust;
  double gripper_mass_kg = 0.1;  ///< the body carrying a commanded grasp's pads
  double gripper_kp_N_per_m = 2e4;   ///< its position hold (world translation; "commanded grasp")
  double gripper_kd_N_s_per_m = 200.0;
  /// true: each grasp pad pushes at most max_normal_force_N however far the object drives it
  /// back (see "grasp" above); false: the earlier model, a PD spring without a cap.
  bool cap_grasp_at_limit = true;
  /// The scene's contact law (stiffness, dissipation, friction transition speed; defaults as in
  /// physics_scene.hpp except vt, see candidate_check_contact()), copied into the PhysicsScene.
  ContactSettings contact = candidate_check_contact();
  /// > 0: each pad's contact stiffness is sized so that the contact's force limit
  /// (max_normal_force_N) over the pad's face penetrates this deep, k = F_max / (A pen), never
  /// softer than the scene's k; 0: the scene's k for every pad (see "Pad stiffness" above).
  double pad_penetration_m = 1e-6;
};

/// One simulated pad of a robot contact (object frame): a limit group of its points (centre of
/// the group, contact face spanning them, x along the first two members) or an ungrouped point
/// (square face of `pad_face_m`). In the order of each pad's first point.
struct PadFootprint {
  Eigen::Vector3d centre_object_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_object = Eigen::Vector3d::UnitZ();  ///< unit, into the object
  Eigen::Vector3d axis_x_object = Eigen::Vector3d::UnitX();  ///< unit, perpendicular to normal
  double size_x_m = 0.0;
  double size_y_m = 0.0;
};
[[nodiscard]] std::vector<PadFootprint> pad_footprints(const RobotContact& contact,
                                                       double pad_face_m);

/// Throws std::invalid_argument naming the field and value (sizes, mass <= 0, force_fraction
/// outside (0, 1], gains < 0, dynamic_over_static outside (0, 1]).
void validate_candidate_pad_settings(const CandidatePadSettings& settings);

/// The PhysicsScene of `candidate`: object at candidate.T_world_object, every structure box a
/// support, each pad_footprints() entry a pad as described above (named "<arm>_<kind>_<i>").
/// No loads. `robot_force_N` (empty, or one entry per profile.robot contact; an empty function
/// keeps the default) overrides the commanded push of that contact's pads as a function of time;
/// the default is the constant force_fraction * max_normal_force_N. Pads start at the
/// penetration of their force at t = 0. `grasp_force_world_N` (empty, or one entry per robot
/// contact): a non-empty function for a grasp puts its pads on a gripper body ("<arm>_gripper",
/// at the pads' mean centre) pushing with that force (world axes, N) as a function of time.
/// Throws std::invalid_argument for bad settings, a robot contact without points, or a
/// robot_force_N / grasp_force_world_N of the wrong size (expected vs actual).
[[nodiscard]] PhysicsScene physics_scene_from_candidate(
    const ObjectModel& object, const EnvironmentModel& environment, const Candidate& candidate,
    const CandidatePadSettings& pads = {},
    const std::vector<std::function<double(double)>>& robot_force_N = {},
    const std::vector<std::function<Eigen::Vector3d(double)>>& grasp_force_world_N = {});

/// The planned press forces of check_candidate_operation under PressForce::planned, per
/// profile.robot contact (0 for grasps): normal force of the contact's first point in the
/// min-norm distribution under gravity alone and under `scale` x the operation (or 0.999 x the
/// margin when that is smaller). ok = false when the QP has no distribution for either.
struct PlannedPressForces {
  bool ok = false;
  std::vector<double> gravity_only_N;
  std::vector<double> loaded_N;
  double qp_margin = 0.0;  ///< margin of the operation at scale 1
};
[[nodiscard]] PlannedPressForces planned_press_forces(const ObjectModel& object,
                                                      const EnvironmentModel& environment,
                                                      const Candidate& candidate,
                                                      const Operation& operation, double scale,
                                                      const StabilitySettings& stability = {});

/// The commanded forces of PressForce::robust and GraspForce::robust, per profile.robot contact:
/// a press's normal force (its first point's; grasps: 0) and a grasp's net force (its points'
/// forces summed, object frame; presses: 0) in h0 (most-interior, gravity only) and in the
/// reference distribution h_ref (the margin LP's optimum at reference_scale = margin; for an
/// infinite margin the most-interior one at reference_scale = max(max_scale, 1)). Each press
/// value is within [0, max_normal_force_N]. ok = false when gravity alone is not held or the
/// margin is negative or NaN (the caller then keeps the limit / the held grasp).
struct RobustContactForces {
  bool ok = false;
  bool gravity_held = false;           ///< h0 exists (gravity_only_N valid even when !ok)
  std::vector<double> gravity_only_N;  ///< h0's press normal forces
  std::vector<double> reference_N;     ///< h_ref's press normal forces
  double reference_scale = 0.0;        ///< the operation scale h_ref holds
  double qp_margin = std::numeric_limits<double>::quiet_NaN();  ///< at scale 1
  double gravity_slack_N = 0.0;        ///< h0's smallest weight / bound slack
  std::vector<Eigen::Vector3d> gravity_only_grasp_object_N;  ///< h0's net grasp forces (presses: 0)
  std::vector<Eigen::Vector3d> reference_grasp_object_N;     ///< h_ref's net grasp forces
  /// Commanded normal force of robot contact `contact` when sigma x the operation is applied
  /// (sigma >= 0): h0 + min(sigma / reference_scale, 1) (h_ref - h0). Throws std::out_of_range
  /// for a bad index.
  [[nodiscard]] double press_force_N(std::size_t contact, double sigma) const;
  /// The same for a grasp's net force on the object (object frame, N).
  [[nodiscard]] Eigen::Vector3d grasp_force_object_N(std::size_t contact, double sigma) const;
};
[[nodiscard]] RobustContactForces robust_contact_forces(const ObjectModel& object,
                                                      const EnvironmentModel& environment,
                                                      const Candidate& candidate,
                                                      const Operation& operation, double max_scale,
                                                      const StabilitySettings& stability = {});

/// The commanded forces of physics_scene_from_candidate (its robot_force_N and
/// grasp_force_world_N) that follow robust contact forces in time: at time t, `at(t, sigma)`
/// gives the forces in effect and sets sigma, the operation scale applied then; nullptr: h0's
/// (`base.gravity_only_*`). Presses (if `presses`) push with press_force_N(c, sigma), grasps (if
/// `grasps`) with grasp_force_object_N(c, sigma) turned into world axes at the candidate's pose;
/// the other entries stay empty (the defaults). `at` is kept by the functions.
struct CommandedForces {
  std::vector<std::function<double(double)>> press_N;
  std::vector<std::function<Eigen::Vector3d(double)>> grasp_world_N;
};
using ForcesAt = std::function<const RobustContactForces*(double t_s, double& sigma)>;
[[nodiscard]] CommandedForces commanded_forces(const Candidate& candidate, bool presses,
                                               bool grasps, const RobustContactForces& base,
                                               ForcesAt at);

/// check_operation on physics_scene_from_candidate(...) with the operation's wrench_tool
/// multiplied by `scale` (>= 0, else std::invalid_argument), at its T_object_tool. Presses push
/// as pads.press_force says (`stability` is the QP's settings for the planned forces).
[[nodiscard]] OperationCheckResult check_candidate_operation(
    const ObjectModel& object, const EnvironmentModel& environment, const Candidate& candidate,
    const Operation& operation, double scale, const CandidatePadSettings& pads = {},
    const OperationCheckSettings& check = {}, const IntegratorSettings& integrator = {},
    const StabilitySettings& stability = {});

}  // namespace holdfast
