#pragma once
// PlanConfigChange (Alg. 1 line 5): the manipulation steps that take the robot and the object
// from one configuration to the next (issue 6).
//
// A change q_a -> q_b becomes a sequence of steps (plan.hpp StepKind): release a robot contact,
// move an arm without the object (transit), make a contact (grasp / press: transit to a
// pre-contact pose backed off along the approach, then a straight approach), and move the object
// with a grasping arm to the new placement (transfer: lift straight up off the support, carry,
// lower onto the new placement). Every arm motion is plan_arm_motion (arm_motion.hpp: OMPL
// RRTConnect in that arm's joint space, the other arm fixed, FCL checks, simplification, timing).
//
// The object is statically stable under gravity at every instant: before each step the contact
// set the object keeps during it (its environment contacts, if it rests, plus the robot contacts
// in TrajectoryStep::holding) is checked with the stability solver (Eq. 2, zero operation
// wrench); orders of releases and new contacts are chosen so that every intermediate set holds.
//
// What is implemented (manipulation.cpp):
//  - Same placement: per arm whose contact (or free joints) differ, R = release (gripper opens /
//    fingertip lifts, straight retreat by approach_distance_m along -z of the tip) and M =
//    transit (plan_arm_motion) to the pre-contact pose + straight approach + close (grasp) or
//    push (press), or a transit to `to`'s joints for an arm that ends free. Every interleaving of
//    the two arms' R/M lists is ranked (more contacts held in between first, i.e. "add new
//    contacts first" before "release first"); the stable ones (every intermediate set holds)
//    are executed in that order until one succeeds; none stable -> no_stable_order. When the
//    pre-contact pose or the straight approach / retreat collides, half approach_distance_m
//    is tried.
//  - Different placement: a carrying (arm, contact) is chosen (a contact held in both, in
//    `from`, in `to`, then the site table in a seeded order, with IK at both placements and at
//    the backed-off poses); the contacts are changed at the start placement to that contact
//    alone (the other arm releases and parks), then
//      * lift / carry / lower (one transfer step) when the grasp ALONE holds the object under
//        gravity (checked at every point: the carry turns the object); lifted along the sum of
//        the support normals (off a table; off a table and away from a wall it leans on), or
//      * a slide along the support (one transfer step: the object keeps its support plane and
//        orientation w.r.t. gravity, translates and turns about the vertical; stable with the
//        supports it has at each 1 cm / 1 degree sample plus the contact; fingers out of the
//        supports) by a grasp, or by a press whose fingertip friction at the largest pressing
//        force beats the supports' friction and that pulls the object along the line through
//        its centre of mass without turning it (press_can_slide with one_press_slide: a press
//        applies no torque, press_slide.hpp);
//      (three object paths are tried: turning while translating, translate then turn, turn
//      then translate; during a slide the object pose is kept on the support plane);
//    then the contacts are changed to `to`'s at the new placement. Up to transfer_options
//    carrying choices are tried until one succeeds. The object's own motion is checked first,
//    from the state the contact change would leave (the slide, or the lift and lower segments;
//    for a two-arm carry the whole carry): a choice whose object motion fails costs no transit.
//    A grasp is two finger pads, each its patch's four corners under the gripper's force limit
//    (candidate.hpp): a grasp near a board's edge holds the board alone (about 0.7 N m against
//    tipping for 20 N on Baxter's 16 x 36 mm fingertips), so a board lifts by one grasp once
//    that grasp's fingers are clear of the supports (an overhang).
//    When no single-arm choice works, both arms press the object and slide it (a couple turns
//    it; one transfer step holding a left and a right press; the presses' quasi-static drag
//    load, press_drag_load, at most max_press_drag_load at every sample), then the two-arm
//    carry below is tried; their failures are added to the message ("...; two-arm carry: ...;
//    two-arm press slide: ..."); the carry works where the object overhangs on two opposite
//    sides (test scene tests/data/duallift/stand.yaml).
//  - When the direct change fails (not for want of a stable contact order), it is tried
//    through rest placements of the object alone on its supports (plan_via_rest_placements),
//    each leg a change of its own: (a) a slide cut into legs of at most slide_leg_max_m /
//    slide_leg_max_rad along an object path planned on the support plane (plan_slide_path:
//    RRTConnect in (u, v, yaw), clear of the structures and of the robot with its arms parked,
//    resting alone except near the ends), so that the arms take turns on a slide no one arm
//    reaches; the same through the scene's initial placement (ManipulationContext::
//    T_world_object_home); (b) a slide to a placement where a grasp site overhangs (its fingers
//    clear of the supports) and a lift from there, the same at the goal end, or both
//    (overhang_tries placements per end). The first route whose legs all plan is taken (legs
//    shared by routes are planned once; with ManipulationContext::spare_threads the routes
//    are planned in parallel, with the same outcome).
//  - An arm that keeps its contact but must end at other joints (after a slide, its IK-tracked
//    joints differ from the target configuration's) first tries its self-motion: the tip fixed,
//    the joints moved along the arm's null space (tight IK projections, one transfer step with
//    the object at rest); only if that fails is the contact released and made again.
//  - Two-arm carry (when no single-arm transfer works): a left and a right grasp site that
//    TOGETHER hold the object alone (Eq. 2, both grasps, zero wrench; checked at every sample
//    of the path) are chosen (sites of `from` and `to` first, then the site table in a seeded
//    order, dual_site_tries IK tries), both grasps
//    are made at the start placement (case 1), then the object follows a Cartesian path: lift
//    straight off the supports by lift_height_m, a straight line (lerp + slerp) to above the
//    target, straight down; both arms' IK at every 1 cm / 1 degree of the object (seeded by the
//    previous sample, tight tolerance so the object stays fixed in both tips), joint jumps
//    > dual_max_joint_step_rad rejected, collisions checked at every 1 degree of joint motion
//    between samples with both arms moving (object-hand touches allowed for both hands,
//    object-support touches only in the lift and lower segments); if it collides the lift is
//    retried at 2x and 4x lift_height_m. Timing: each segment lasts the max over both arms of
//    segment_duration_s (velocity_scale for the carry, straight_velocity_scale for lift and
//    lower). It is ONE TrajectoryStep of kind transfer whose `arm` is the left arm: in a
//    two-arm transfer BOTH arms move and `holding` has both grasps (left first).
//  - Straight segments: IK polylines along the Cartesian path (seeded from the neighbour,
//    midpoints where the joint interpolation strays by > straight_tolerance_m or 1 degree),
//    checked by check_arm_path (1 cm / 1 degree, intended touches as kTouch), timed by
//    time_arm_path at straight_velocity_scale. Gripper changes take |delta| / gripper_speed_mps.
//  - Seeds: each motion derives its seed from motion.seed and a call counter, as do the
//    scattered start joints of a contact's IK (an IK target farther than the arm's chain length
//    is not solved, its count still taken); an IK call with random restarts derives its seed
//    from motion.seed, its target and its start joints (IkCache).
//
// Thread-safety: the context is only read (its spare_threads counter, placement_cache and
// ik_cache are thread-safe); calls may run in parallel threads.

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "holdfast/model/collision.hpp"
#include "holdfast/model/environment.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/settings.hpp"
#include "holdfast/plan/arm_motion.hpp"
#include "holdfast/plan/candidate.hpp"
#include "holdfast/plan/plan.hpp"
#include "holdfast/plan/press_slide.hpp"
#include "holdfast/plan/slide_path.hpp"
#include "holdfast/plan/sampler.hpp"

namespace holdfast {

struct ManipulationSettings {
  ArmMotionSettings motion;  ///< each arm motion (planning budget per motion, limits, seed)
  /// Pre-contact pose: the gripper backed off this far (m) against its approach direction
  /// before a grasp / press, and after a release.
  double approach_distance_m = 0.06;
  /// Transfer: the object is lifted this far (m) along the support normals before it is
  /// carried, and lowered from as far off the new placement.
  double lift_height_m = 0.04;
  /// Before a grasp and for a release the jaws open this much (m) wider than the grasped
  /// thickness on each side (within GripperGeometry::max_opening_m), not fully: a fully opened
  /// finger can enter a neighbouring box of the object.
  double grasp_clearance_m = 0.005;
  /// Gripper opening / closing speed (m/s), for the timing of grasp and release steps.
  double gripper_speed_mps = 0.05;
  /// IK attempts for pre-contact, lift and transfer poses (seeded from motion.seed).
  int ik_attempts = 8;
  /// Friction pyramid edges etc. of the gravity checks.
  StabilitySettings stability;
  /// Straight segments (approach, retreat, lift, lower) move at this fraction (0, 1] of the URDF
  /// joint velocity limits (motion.velocity_scale is for transits and carries).
  double straight_velocity_scale = 0.1;
  /// A slide by two presses (pushing at their full force): at every sample the share of their
  /// friction the supports' kinetic friction needs (press_drag_load, press_slide.hpp) must be
  /// at most this. holdfast verify, example plans: slides needing up to 0.93 held, 1.06 and
  /// 1.25 lost the object or drifted.
  double max_press_drag_load = 0.95;
  /// A one-arm carry is held when the grasp alone holds the object at every point under its
  /// weight and the inertia of the timed motion (the object's acceleration a: load m (g - a), as
  /// holdfast verify loads it); when it does not, the same path is taken this many times slower
  /// (accelerations / stretch^2), in turn. At least one; each >= 1, non-decreasing.
  std::vector<double> carry_stretches{1.0, 2.0, 4.0};
  /// A lift (one grasp or two, nothing else touching the object) is planned only where the
  /// grasps alone hold carry_margin times the object's weight (Eq. 2, at both placements and at
  /// every point of the carry, with the carry's inertia above): the safety factor of a carry, as
  /// required_margin is an operation's. holdfast verify, the stool at the fine size: at 1 two
  /// of its carries slipped 6.6 and 9.6 mm, from grasps holding 1.03-1.10 times the board's
  /// weight; at 1.1 every step of its plan holds (5 changes, planned in 37 s instead of 5 s); at
  /// 1.15 it finds no sequence within 1,000 removed links (84 s). Finite, >= 1. plan_task sets
  /// it from the scene's settings.stability.carry_margin (or PlannerOptions::carry_margin).
  double carry_margin = StabilitySettings{}.carry_margin;
  /// A slide by one press must pass press_can_slide with these limits (press_slide.hpp: a press
  /// cannot turn the object or drag it off the line through its centre of mass); other slides
  /// are left to two presses. Limits of pi (or more) allow every slide, as holdfast planned
  /// before (holdfast verify lost the object in every such slide of the example plans).
  PressSlideLimits one_press_slide;
  /// A straight segment is a joint-space polyline between IK solutions along the Cartesian
  /// line; a midpoint is added wherever the joint interpolation strays from the line by more
  /// than this (m) or by more than 1 degree.
  double straight_tolerance_m = 0.002;
  /// Transfer: at most this many (arm, contact) choices are planned before giving up.
  int transfer_options = 6;
  /// Transfer: at most this many site-table (arm, site) pairs are tried with IK (after the
  /// cheap geometric and gravity filters).
  int transfer_site_tries = 120;
  /// Two-arm press slide and carry (used when no single-arm transfer works): at most this many
  /// (left site, right site) press pairs, and grasp pairs, that pass the cheap filters (Eq. 2
  /// with the pair at both placements, fingers out of the supports; 0: neither) get IK at the
  /// start placement...
  int dual_site_tries = 24;
  /// ...and at most this many of them are planned (contacts, carry) before giving up.
  int dual_options = 4;
  /// Two-arm carry and press slide: the largest joint change (rad) of either arm between two
  /// consecutive IK samples of the object path (1 cm / 1 degree of the object apart); larger =
  /// IK jump.
  double dual_max_joint_step_rad = 0.15;
  /// A slide the direct transfer cannot make is tried in legs of at most slide_leg_max_m and
  /// slide_leg_max_rad (then one leg more), through rest placements on the way (the object alone
  /// on its supports), with at most slide_waypoints of them (0: off).
  int slide_waypoints = 8;
  double slide_leg_max_m = 0.25;
  double slide_leg_max_rad = 0.8;
  /// The object's path for such a slide (searched on the support plane, plan_slide_path)...
  SlidePathSettings slide_path;
  /// ...where the object must rest alone except within this (scaled) distance of either end.
  double slide_end_zone_m = 0.1;
  /// A change the direct transfer cannot make is tried through rest placements where a grasp
  /// lifts the object: the object slid along the support until a grasp site overhangs (fingers
  /// clear of the supports), up to overhang_tries such placements near each end (0: off).
  /// The routes grow as tries + tries + tries^2 and cost most of a failing change's time
  /// (stool and wave_cut at fine size plan the same with 1, in 0.53-0.65x the time), but the
  /// stool at medium size needs a route through both ends' second overhang: with 1 it finds no
  /// feasible sequence.
  int overhang_tries = 2;
  /// Slide distances tried for those placements: every overhang_step_m up to overhang_max_m.
  double overhang_step_m = 0.01;
  double overhang_max_m = 0.6;
  /// Plan a change's arm motions (the transits' RRTConnect searches) only once a dry run of its
  /// other steps (approaches, contact orders, IK, carries) holds, transits taken to reach their
  /// goals: the same results (unless a search fails where its dry run went on), fewer searches
  /// (wave_cut at the fine size: 12.4-13.1 -> 6.5 s, the same plan). false: every attempt for
  /// real.
  bool motions_last = true;
  /// Where an arm goes when it lets go of the object before a transfer (s0..w2).
  ArmVector park_left = CandidateSamplerSettings{}.park_left;
  ArmVector park_right = CandidateSamplerSettings{}.park_right;
};

/// Throws std::invalid_argument naming the field and value for settings out of range.
void validate(const ManipulationSettings& settings);

/// Results of configuration changes' sub-computations keyed by everything they read (a vector
/// of numbers), shared by the changes planned with one context (plan_task makes one of each per
/// run), each computed once; thread-safe. An entry is the value any change would compute, so
/// the results are the same with or without a cache.
template <typename Value>
class SharedResults {
 public:
  /// The value for `key`, if computed.
  [[nodiscard]] std::optional<Value> find(const std::vector<double>& key) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    return it->second;
  }
  void insert(const std::vector<double>& key, Value value) {
    const std::lock_guard<std::mutex> lock(mutex_);
    entries_.emplace(key, std::move(value));  // a concurrent equal computation: either is the same
  }
  /// The number of values held.
  [[nodiscard]] std::size_t size() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return entries_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::vector<double>, Value> entries_;
};

/// A PlacementCache entry: the poses found (none: `found` false).
struct PlacementResult {
  bool found = false;
  std::vector<Pose> poses;
  long long stability_solves = 0;  ///< of the computation (counted again on every use)
};

/// Sub-results of configuration changes that depend only on object placements and the settings
/// (no robot configuration, no per-change seed): the rest placements for a lift near a
/// placement, and the object's slide path between two placements (seeded by its end poses).
class PlacementCache : public SharedResults<PlacementResult> {
 public:
  using Entry = PlacementResult;
};

/// Results of the restarting IK calls of configuration changes (an arm's joints for a tip pose
/// from a start q, or none: no value inside), keyed by arm, target, start joints and settings,
/// motion.seed included. Such a call's restart seeds come from its key, so its result is the
/// same wherever the key comes back: most of these calls fail (random restarts over the whole
/// joint space find nothing) and the same targets come back. plan_task seeds each change from
/// its (from, to) pair, so the calls shared are those of one change: its dry and real runs and
/// its routes' legs (which take the change's settings). Keyed without the seed (measured,
/// stool at the fine size) 22 % fewer calls would be solved, but the plans change with their IK
/// solutions: stool 24.0 -> 21.2 s (the same plan), wave_cut 5.5 -> 3.8 s, rectangle_cut 1.8 ->
/// 3.0 s (other plans).
class IkCache : public SharedResults<std::optional<ArmVector>> {};

/// Verdicts of Eq. 2 for robot contacts alone (no supports) under a load (true: held): the
/// lifts, carry points and two-arm holds of configuration changes. Keyed by the whole stability
/// problem (in the object frame: contact points, normals, friction, limits, load) and the
/// stability settings. Such a problem depends on the placement only through the load's
/// direction in the object frame, which most placements share (the stool at fine size asks
/// about 220,000, 21,000 of them distinct).
class HoldCache : public SharedResults<bool> {};

/// What a configuration change reads; everything outlives the calls.
struct ManipulationContext {
  const RobotModel& robot;
  /// make_manipulation_collision_model(robot, object, environment) for sampled candidates
  /// (the plain make_scene_collision_model flags most of them, see that function).
  const CollisionModel& collision;
  const ObjectModel& object;
  const EnvironmentModel& environment;
  const SiteTable& sites;  ///< the sampler's site table (RobotContact::site indexes it)
  const GripperGeometry& gripper;
  /// The scene's initial object pose (q0's), or nullptr: slides across the workspace may pass
  /// through it (both arms reach it).
  const Pose* T_world_object_home = nullptr;
  /// Idle worker threads a change may borrow (plan_task's workers that have no change left to
  /// plan), or nullptr: none. The rest-placement routes of a change are then planned in
  /// parallel; the route taken is the same (the first in order whose legs all plan).
  std::atomic<int>* spare_threads = nullptr;
  /// Placement-only sub-results shared by the changes (see PlacementCache), or nullptr.
  PlacementCache* placement_cache = nullptr;
  /// Restarting IK results shared by the changes (see IkCache), or nullptr.
  IkCache* ik_cache = nullptr;
  /// Robot-only stability verdicts shared by the changes (see HoldCache), or nullptr.
  HoldCache* hold_cache = nullptr;
};

enum class ConfigChangeStatus {
  planned,
  unchanged,          ///< q_a and q_b are the same configuration: no steps
  no_stable_order,    ///< no order of releases / contacts keeps the object stable under gravity
  no_transfer_grasp,  ///< the object must move but no grasp can carry it between the placements
  ik_failed,          ///< a pre-contact / lift pose (or a slide) has no IK solution
  motion_failed,      ///< an arm motion found no path within its budget, or a straight
                      ///< segment collides (see message)
};
/// "planned", "unchanged", "no_stable_order", "no_transfer_grasp", "ik_failed", "motion_failed".
[[nodiscard]] const char* to_string(ConfigChangeStatus status);

struct ConfigChangeResult {
  ConfigChangeStatus status = ConfigChangeStatus::motion_failed;
  std::string message;  ///< which step failed and why (empty when planned)
  std::vector<TrajectoryStep> steps;
  int motions = 0;                ///< arm motions (plan_arm_motion calls) in the steps
  long long stability_solves = 0; ///< gravity checks made
  double planning_s = 0.0;        ///< wall time of the call

  [[nodiscard]] bool ok() const {
    return status == ConfigChangeStatus::planned || status == ConfigChangeStatus::unchanged;
  }
};

/// The collision model the manipulation planner needs for candidates of sample_candidates: the
/// scene model (make_scene_collision_model) plus the structural pairs the sampler also ignores
/// when it checks candidates (same rule as sampler.cpp): robot link pairs colliding in more than
/// 30 % of 300 seeded random arm configurations (e.g. <side>_upper_shoulder / <side>_upper_elbow
/// whenever s1 bends) and static robot links (torso, pedestal, head) overlapping an environment
/// structure. With the plain scene model, most sampled candidates are "in collision" (their
/// shoulder and elbow cylinders touch) and every change from them fails as start_invalid.
[[nodiscard]] CollisionModel make_manipulation_collision_model(const RobotModel& robot,
                                                               const ObjectModel& object,
                                                               const EnvironmentModel& environment);

/// Plans the change from `from` to `to` (Alg. 1 line 5). Expected failures are statuses;
/// throws std::invalid_argument for invalid settings. Deterministic for settings.motion.seed
/// unless a wall-clock budget cuts a motion.
[[nodiscard]] ConfigChangeResult plan_configuration_change(const ManipulationContext& context,
                                                           const Candidate& from,
                                                           const Candidate& to,
                                                           const ManipulationSettings& settings);

}  // namespace holdfast
