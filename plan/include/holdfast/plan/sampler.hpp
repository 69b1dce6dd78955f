#pragma once
// Candidate configurations Q_s on real geometry (Alg. 1 line 1; paper Sec. V "Generating a Set
// of Candidate Configurations").
//
// Pipeline (sample_candidates):
//  1. Contact profiles from geometry: placements (x, y, yaw) of every resting object face on
//     every group of coplanar upward support faces, evenly at a step, overhanging edges included;
//     placements with a side face flush against a vertical support face (leaning on a wall); the
//     environmental contacts of a placement are ALL overlaps of object faces with coplanar support
//     faces (so a board bridging a gap touches two supports). Robot contact sites on the object:
//     grasp sites (two pads pinching a thin part at an outer edge, opening within the gripper's
//     range) and press sites (a fingertip on a face), discretized at a step.
//  2. Per candidate (placement, left choice, right choice): the object rests as the profile says
//     (no penetration of supports, stable under gravity with its contacts), pads and fingertips
//     not inside a support; then the kinematic filter (IK within joint limits, collision-free
//     except the intended contacts, force polytope within the joint torque limits after gravity).
//     Cheap necessary tests run first and never change the answer: a reach bound through the
//     shoulder and wrist joints (ArmReachBound) drops tip poses no joint vector reaches before
//     any IK; a family member whose robot-free (or single-arm) sub-profile already passed the
//     gravity check skips it (Def. 1: more contacts, a superset of force distributions); the
//     support-penetration and access tests skip shape pairs whose enclosing spheres are apart.
//  3. Operation access of each kept candidate (access.hpp).
// Selection is structured like the paper's Q_s (contact profiles (C_e, C_r) mapped to
// placements), so that containment (Def. 1) relates many candidates: the placements are taken
// in windows of consecutive placements along a grid row (nested overhang regions), windows in a
// seeded order (std::mt19937_64); for each placement its family of robot choices is evaluated
// and kept before the next: no robot contact; each arm alone at the first sites_per_arm sites
// (in one seeded site order shared by all placements) that pass for it; both arms at every
// pair of those sites. Families are evaluated by the workers one placement each and
// consumed in window order until `target` candidates are kept; the kept set is listed by
// placement (enumeration order), each family in evaluation order.
// Deterministic for a seed, independent of the thread count. IK restarts are seeded from (seed, placement, arm, site), and
// per-arm results (reach, IK, torque) are memoized under that key, so neither the thread count
// nor the evaluation timing changes any answer.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/environment.hpp"
#include "holdfast/model/geometry.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/settings.hpp"
#include "holdfast/model/task.hpp"
#include "holdfast/plan/access.hpp"
#include "holdfast/plan/candidate.hpp"

namespace holdfast {

// ---------------------------------------------------------------------------------------------
// Gripper and sites

/// The parallel gripper's geometry and force limits, in the GRIPPER frame: origin at the grasp
/// point between the pad centres (for a press: the closed fingertips' contact point), z =
/// approach direction (towards the object), y = finger travel (closing axis), x = y × z. The
/// axes are those of Baxter's <side>_gripper (endpoint) link; its origin lies
/// endpoint_beyond_pad_m beyond the pad centres (grasp) / endpoint_behind_tip_m behind the
/// fingertips (press; the blades reach 1.7 mm beyond the tip pads).
/// Defaults: the project's robots/baxter/baxter.urdf (electric gripper, extended narrow fingers
/// in slot 1, basic hard tips; ../shared/reference/baxter_facts.md §8): inner tip gap -3.0 mm
/// (closed) to 38.7 mm (open); finger blades 0.1127 m; tip pads 16 x 6.5 x 37 mm whose centre is
/// 0.1177 m above gripper_base, the endpoint 0.1327 m; gripper body a 0.1 m long, r 0.029 m
/// cylinder along y at gripper_base (taken as its bounding block).
struct GripperGeometry {
  double min_opening_m = 0.0;
  double max_opening_m = 0.0387;
  double closed_gap_m = -0.003;        ///< inner gap at finger joint 0 (gap = closed + 2 q)
  double finger_width_m = 0.016;       ///< along gripper x
  double finger_thickness_m = 0.0135;  ///< along gripper y, outside the pad surface
  /// How far the fingertip reaches beyond the pad centre along +z (half the pad length).
  double tip_beyond_pad_m = 0.0185;
  double endpoint_beyond_pad_m = 0.015;
  double endpoint_behind_tip_m = 0.0052;  ///< to the finger blades' ends (0.1379 m above gripper_base)
  /// Depth of the pad centre from the grasped edge (m).
  double pad_depth_m = 0.02;
  /// The finger pad's contact patch: width along gripper x, length along gripper z (the
  /// approach). Baxter's basic soft fingertip is 0.016 x 0.008 x 0.036 m (baxter_facts.md §7).
  /// A grasp pad is this rectangle's four corners sharing the grip force limit (limit group).
  double pad_width_m = 0.016;
  double pad_length_m = 0.036;
  Eigen::Vector3d body_size_m{0.058, 0.10, 0.058};  ///< block around gripper_base
  double body_centre_z_m = -0.1177;  ///< gripper_base below the pad centre
  /// Grip force limit per pad (N, the total over the pad's patch): the finger joints' effort in the URDF is 20 N; no published
  /// grip force was found (baxter_facts.md §8), so 20 N rather than the unsourced ~35 N.
  double grip_force_limit_N = 20.0;
  /// Press force limit (N): Baxter's rated payload 2.2 kg incl. end effector -> ~21.6 N; 20 N.
  /// (The torque check decides per arm configuration whether it is actually producible.)
  double press_force_limit_N = 20.0;
  /// Finger pad friction (hard plastic tips on foam board; assumed, no measurement).
  double pad_mu = 0.5;
};

/// A grasp site: two pads pinching opposite parallel faces of one object box near an outer edge.
struct GraspSite {
  int box_index = -1;
  int face_a = -1;  ///< index into ObjectModel::faces(); its outward normal is the closing axis
  int face_b = -1;  ///< the opposite face
  int edge = 0;     ///< 0..3: which edge of face_a (+u, -u, +v, -v)
  Eigen::Vector3d pad_a_object_m = Eigen::Vector3d::Zero();  ///< pad centre on face_a
  Eigen::Vector3d pad_b_object_m = Eigen::Vector3d::Zero();  ///< pad centre on face_b
  Eigen::Vector3d approach_object = Eigen::Vector3d::UnitX();  ///< unit, in face_a's plane, inward
  double opening_m = 0.0;  ///< jaw opening = distance between the faces
  /// The gripper pose in the object frame (see GripperGeometry for the frame).
  Pose T_object_gripper = Pose::Identity();
};

/// A press site: the closed fingertip pushing on a face along its inward normal.
struct PressSite {
  int face = -1;  ///< index into ObjectModel::faces()
  Eigen::Vector2d uv_m = Eigen::Vector2d::Zero();
  Eigen::Vector3d point_object_m = Eigen::Vector3d::Zero();
  Pose T_object_gripper = Pose::Identity();
};

/// The object's site tables; RobotContact::site indexes the table of its kind.
struct SiteTable {
  std::vector<GraspSite> grasp;
  std::vector<PressSite> press;
};

/// Grasp and press sites of `object`, spaced by `step_m` along edges / over faces, kept
/// `margin_m` from face corners and edges. Grasp sites only where the box's thickness between
/// two opposite faces lies in [min_opening_m, max_opening_m] and the edge is an outer edge (the
/// fingers would not enter another box of the object). Press sites on faces on the object's
/// convex hull. Deterministic order: boxes, faces, edges, then along the edge / grid row-major.
/// `press_step_m` (0: = step_m) spaces the press grid separately (a face grid grows as 1/step²,
/// an edge row as 1/step).
[[nodiscard]] SiteTable make_sites(const ObjectModel& object, const GripperGeometry& gripper,
                                   double step_m, double margin_m, double press_step_m = 0.0);

/// The gripper's solid parts (fingers, body) as boxes in the gripper frame, for the given jaw
/// opening (0: fingers closed, a press).
[[nodiscard]] std::vector<PlacedShape> gripper_shapes(const GripperGeometry& gripper,
                                                      double opening_m);

/// The robot contact of a site, with points in the object frame (normals into the object) and
/// the gripper's force limit and pad friction.
[[nodiscard]] RobotContact grasp_contact(const GraspSite& site, int site_index, Arm arm,
                                         const ObjectModel& object, const GripperGeometry& gripper);
[[nodiscard]] RobotContact press_contact(const PressSite& site, int site_index, Arm arm,
                                         const ObjectModel& object, const GripperGeometry& gripper);

// ---------------------------------------------------------------------------------------------
// Regions and placements

/// A convex polygon in 2-D, counter-clockwise.
using Polygon2 = std::vector<Eigen::Vector2d>;

/// Signed area (m², > 0 for counter-clockwise).
[[nodiscard]] double polygon_signed_area(const Polygon2& polygon);

/// Convex hull of 2-D points, counter-clockwise, collinear points dropped (Andrew's monotone
/// chain). Fewer than 3 points come back sorted by x, then y.
[[nodiscard]] Polygon2 convex_hull(Polygon2 points);

/// Intersection of two convex polygons (Sutherland-Hodgman): counter-clockwise, with
/// near-duplicate vertices (closer than 1e-9 m) merged; empty when they do not overlap.
[[nodiscard]] Polygon2 clip_convex_polygon(const Polygon2& subject, const Polygon2& clip);

/// Every environmental contact of the object at T_world_object: for each object face and each
/// support face that are coplanar (opposite normals within `angle_tolerance_rad`, plane distance
/// within `plane_tolerance_m`), the overlap polygon in the object face's (u, v) frame, if its
/// area is at least `min_area_m2`. mu = min(object mu, structure mu); material =
/// "object_material/structure_material". Order: support faces, then object faces.
[[nodiscard]] std::vector<EnvironmentContact> environment_contacts_at(
    const ObjectModel& object, const EnvironmentModel& environment, const Pose& T_world_object,
    double plane_tolerance_m = 1e-6, double angle_tolerance_rad = 1e-6, double min_area_m2 = 1e-6);

/// Separating-axis test of two solid boxes (sizes, centred on their frames): true when they
/// interpenetrate by more than `tolerance_m` along every axis (touching faces do not count).
[[nodiscard]] bool boxes_penetrate(const Pose& T_world_a, const Eigen::Vector3d& size_a,
                                   const Pose& T_world_b, const Eigen::Vector3d& size_b,
                                   double tolerance_m);

/// True when any of `shapes` (boxes, in a frame placed at T_world_frame) penetrates a structure
/// box by more than tolerance_m. Non-box shapes are tested by their bounding box.
[[nodiscard]] bool shapes_penetrate_environment(const std::vector<PlacedShape>& shapes,
                                                const Pose& T_world_frame,
                                                const EnvironmentModel& environment,
                                                double tolerance_m);

/// The object pose that puts object face `face` flat on the support face frame T_world_support
/// (face normal opposite to the support normal), its centre at (x, y) of the support frame,
/// turned by yaw about the support normal.
[[nodiscard]] Pose rest_pose(const BoxFace& face_object, const Pose& T_world_support, double x_m,
                             double y_m, double yaw_rad);

/// One placement: an object pose and its environmental contacts.
struct Placement {
  Pose T_world_object = Pose::Identity();
  std::vector<EnvironmentContact> environment;
  int resting_face = -1;  ///< the object face down on the primary support
  bool leaning = false;   ///< true when generated against a vertical face
};

// ---------------------------------------------------------------------------------------------
// Settings, counts, results

/// Step sizes and the size target a resolution maps to.
struct SamplerSteps {
  double position_step_m = 0.05;  ///< placement grid on the supports
  int yaw_steps = 4;              ///< yaws in [0, 2 pi)
  double site_step_m = 0.05;      ///< robot sites along edges / over faces
  std::size_t target_count = 560; ///< candidates kept (placements are evaluated until reached)
};

/// The resolution presets: coarse / medium / fine aim at the paper's |Q_s| = 144, 560, 1172.
[[nodiscard]] SamplerSteps sampler_steps(SamplerResolution resolution);

/// Everything the sampler does, with defaults. (The scene's SamplerSettings gives resolution and
/// seed; the rest are these defaults unless a program sets them.)
struct CandidateSamplerSettings {
  SamplerResolution resolution = SamplerResolution::medium;
  /// 0: the resolution's own target and steps; N > 0: keep N candidates, with the steps of the
  /// coarsest preset whose target is >= N, or beyond 1172 the fine steps refined by
  /// sqrt(N / 1172) so there are enough placements (scaling studies, 10,000+).
  std::size_t target_count = 0;
  std::uint64_t seed = 1;
  int threads = 2;  ///< worker threads (>= 1); the result does not depend on it
  GripperGeometry gripper;
  /// A face is a resting face only if the object on it would tip over only beyond this angle
  /// (static tipping margin; excludes a thin board standing on its edge).
  double min_tipping_angle_rad = 0.1745;  // 10 degrees
  /// Smallest share of the resting face its support polygon must cover (the convex hull of its
  /// contact regions: a board bridging two supports counts the span between them).
  double min_support_fraction = 0.3;
  /// Robot choices (none / left site / right site / both) kept per placement at most.
  int max_choices_per_placement = 48;
  /// Structured selection (see sample_candidates): per placement, each arm alone at up to this
  /// many sites that pass for it, and both arms at every pair of them (different sites): a
  /// family of at most 1 + 2 k + k^2 candidates forming a containment lattice. 1 measured best
  /// (solve ratio and fewest impossible tasks on the four examples; 2 and 3 keep fewer
  /// placements and lose variety).
  int sites_per_arm = 1;
  /// Placements are taken in windows of up to this many consecutive placements of one grid row
  /// (same face and yaw; the overhang steps, so the regions nest), windows in a seeded order.
  /// 4 measured best (8: slightly higher solve ratio, but one more impossible task at coarse).
  int placements_per_window = 4;
  /// Sites tried per arm and placement (in the shared seeded site order) to find them.
  int site_tries_per_arm = 12;
  /// At most this share of the kept set may have no robot contact (further ones are skipped and
  /// counted). With the structured selection a placement contributes at most one robot-free
  /// candidate (1 of up to 1 + 2 k + k^2 = 4 kept for k = 1), so the cap binds only where the
  /// arms reach little (then further placements fill the set with robot contacts). Kept at
  /// 25 %: above it, robot-free candidates (which pass far more often) would crowd the set.
  double max_robot_free_share = 0.25;
  double site_margin_m = 0.02;
  /// Press sites are spaced this many site steps apart, so that presses (a face grid) do not
  /// outnumber grasps (edge rows) by an order of magnitude.
  double press_step_factor = 2.0;
  /// Press sites only on faces whose world normal has z >= this (the finger pushes down-ish).
  double press_min_normal_z = 0.5;
  double penetration_tolerance_m = 1e-6;
  /// The tool's approach side (access.hpp), m.
  double approach_length_m = 0.3;
  /// Friction pyramid edges for the gravity check and the force polytopes.
  int friction_edges = 8;
  /// The pose of an arm that does not touch the object (s0..w2): turned out to the side and
  /// raised, hand near (0.06, +-0.87, 0.06) m, clear of the torso and of tables in front
  /// (checked with the project's collision model); the right arm mirrors the left.
  Eigen::Matrix<double, 7, 1> park_left{0.8, -1.0, 0.0, 1.6, 0.0, 1.0, 0.0};
  Eigen::Matrix<double, 7, 1> park_right{-0.8, -1.0, 0.0, 1.6, 0.0, 1.0, 0.0};
  /// IK (inverse_kinematics.hpp) per gripper pose: attempts (the first from Baxter's neutral
  /// arm, the rest seeded random restarts) and iterations per attempt.
  int ik_attempts = 3;
  int ik_iterations = 60;
  double ik_position_tolerance_m = 1e-4;
  double ik_orientation_tolerance_rad = 1e-3;
  /// Check the robot (IK, robot collisions, torques) when a robot model is given.
  bool kinematic_filter = true;
};

/// The steps actually used for these settings.
[[nodiscard]] SamplerSteps effective_steps(const CandidateSamplerSettings& settings);

/// What happened, counted over the whole run.
struct SamplerCounts {
  std::size_t regions = 0;      ///< distinct environmental contact profiles over all placements
  std::size_t placements = 0;   ///< valid object placements (not penetrating, touching)
  std::size_t rejected_placements = 0;  ///< penetrating a support or too little support
  std::size_t grasp_sites = 0;  ///< site table sizes
  std::size_t press_sites = 0;
  std::size_t robot_contact_choices = 0;  ///< choice space: (placement, left, right) choices
  std::size_t evaluated = 0;    ///< choices evaluated before the target was reached
  std::size_t unsupported = 0;  ///< the object would not stay (unstable under gravity)
  std::size_t pad_in_support = 0;  ///< a pad/fingertip/gripper penetrates a support
  /// Tip pose beyond the arm's reach bounds (|w2 - s0| polyline, then ArmReachBound): no IK
  /// attempted. Most unreachable sites end here; ik_failures are the rest.
  std::size_t out_of_reach = 0;
  std::size_t ik_failures = 0;
  std::size_t collisions = 0;   ///< robot/object/environment collisions (not intended contacts)
  std::size_t torque_rejections = 0;
  std::size_t skipped_robot_free = 0;  ///< valid but beyond max_robot_free_share
  std::size_t kept = 0;
  // Seconds spent (summed over threads) in each stage.
  double geometry_s = 0.0;
  double ik_s = 0.0;
  double collision_s = 0.0;
  double torque_s = 0.0;
  double access_s = 0.0;
  /// Wall seconds before the first family is evaluated (sites, placements, collision model,
  /// per-placement site lists); included in geometry_s.
  double setup_s = 0.0;
  double wall_s = 0.0;
  bool robot_checked = false;   ///< the kinematic filter ran (a robot model was given)
};

struct SamplerProgress {
  std::size_t evaluated = 0;
  std::size_t pool = 0;
  std::size_t kept = 0;
  std::size_t target = 0;
};
using SamplerProgressCallback = std::function<void(const SamplerProgress&)>;

/// What the sampler reads. `robot` may be null: then no kinematic filter runs (geometry,
/// gravity, access only) and the arms' joints stay at the park poses.
struct SamplerInputs {
  const ObjectModel& object;
  const EnvironmentModel& environment;
  const TaskModel& task;
  const RobotModel* robot = nullptr;
};

/// The sampled set Q_s.
struct SampledCandidates {
  std::vector<Candidate> candidates;
  std::vector<AccessMask> access;  ///< per candidate: bit k = operation k accessible
  SiteTable sites;
  SamplerCounts counts;
  CandidateSamplerSettings settings;
  SamplerSteps steps;
};

/// Alg. 1 line 1. Throws std::invalid_argument for settings out of range (threads < 1, steps
/// <= 0, ...). Calls `progress` (if set) from the calling thread after each chunk.
[[nodiscard]] SampledCandidates sample_candidates(const SamplerInputs& inputs,
                                                  const CandidateSamplerSettings& settings,
                                                  const SamplerProgressCallback& progress = {});

/// All placements for the given steps (step 1 of the pipeline), in the sampler's order.
/// `rejected` (if given) counts placements dropped as penetrating or poorly supported.
[[nodiscard]] std::vector<Placement> enumerate_placements(const ObjectModel& object,
                                                          const EnvironmentModel& environment,
                                                          const CandidateSamplerSettings& settings,
                                                          const SamplerSteps& steps,
                                                          std::size_t* rejected = nullptr);

/// A necessary condition for an arm to reach a tip pose, from the rigid offsets of its chain
/// (the sampler's reach pre-filter before IK). The s1 joint origin p1 lies on a circle around
/// the s0 axis; the w1 joint origin p5 lies on a circle around the w2 axis that the tip pose
/// fixes (q6 free); |p5 - p1| is at most the sum of the offsets between them. Joint limits are
/// ignored, so it never rejects a pose that some joint vector reaches.
struct ArmReachBound {
  Eigen::Vector3d shoulder_centre_m = Eigen::Vector3d::Zero();  ///< circle of p1, world
  Eigen::Vector3d shoulder_normal = Eigen::Vector3d::UnitZ();   ///< the s0 axis, world
  double shoulder_radius_m = 0.0;
  double upper_chain_m = 0.0;  ///< bound on |p5 - p1|
  Pose T_tip_j6 = Pose::Identity();  ///< w2's frame (after its rotation) in the tip frame
  Eigen::Vector3d wrist_axis_j6 = Eigen::Vector3d::UnitZ();     ///< w2 axis, in w2's frame
  Eigen::Vector3d wrist_centre_j6_m = Eigen::Vector3d::Zero();  ///< circle of p5, w2's frame
  Eigen::Vector3d wrist_e1_j6 = Eigen::Vector3d::UnitX();       ///< p5 - centre at q6 = 0, unit
  double wrist_radius_m = 0.0;
};

/// The bound of `arm` (its precomputed chain, root frame = world).
[[nodiscard]] ArmReachBound make_arm_reach_bound(const ArmChain& arm);

/// A lower bound (m) of how far the tip pose T_world_tip (the arm's tip link) is beyond reach:
/// > 0 means no joint vector reaches it; <= 0 decides nothing.
[[nodiscard]] double arm_reach_excess_m(const ArmReachBound& bound, const Pose& T_world_tip);

/// The obstacles for the access check of a candidate: structure boxes, the gripper shapes of
/// each arm in contact and, when `robot` is given, the robot links' collision shapes at the
/// candidate's joints (hand/gripper links included).
[[nodiscard]] AccessObstacles candidate_obstacles(const Candidate& candidate,
                                                  const SiteTable& sites,
                                                  const EnvironmentModel& environment,
                                                  const GripperGeometry& gripper,
                                                  const RobotModel* robot);

}  // namespace holdfast
