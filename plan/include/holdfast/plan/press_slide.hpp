#pragma once
// What one fingertip press can slide (quasi-static pushing). A press is a point contact: it
// applies no torque about its normal.
//  - A turn: the supports' friction resists it and nothing balances it.
//  - A drag off the line through the centre of mass. With the press at P, pushing down with F,
//    and the weight W at G (horizontal projections), the supports' friction in a translation
//    acts at the centre of pressure C = (W G + F P) / (W + F), on the line PG. A drag along d has
//    a moment about C unless d lies along PG, so the object swings round towards trailing behind
//    the press (a pull; by up to the angle between d and PG) or away from it (a push, unstable).
// Two presses (a couple) or a grasp can make either. The planner's slide check is static (Eq. 2
// under gravity along the path), so it cannot see this; the planner asks press_can_slide before
// it slides with one press, plan_check lists the plan's slides that fail it, holdfast verify
// replays them.

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/geometry.hpp"
#include "holdfast/model/object.hpp"
#include "holdfast/plan/candidate.hpp"

namespace holdfast {

struct PressSlideLimits {
  double max_turn_rad = 0.017453292519943295;  ///< 1 degree
  /// Off the line by more than this: expect the object to turn by about as much. Default
  /// `holdfast verify`'s motion rotation tolerance (2 degrees).
  double max_off_line_rad = 0.03490658503988659;
  /// A smaller displacement of the centre of mass is not a translation (m).
  double min_translation_m = 1e-3;
};

/// Throws std::invalid_argument naming the field for a limit that is negative or not finite.
void validate(const PressSlideLimits& limits);

/// Angle between the centre of mass's horizontal (world xy) displacement from T_world_object_start
/// to T_world_object_end and the horizontal direction from the centre of mass to the press point
/// at the start: 0 pulls straight through the centre of mass, pi pushes straight at it; 0 for a
/// press within 1 mm of right above it; NaN when the centre of mass moves less than
/// limits.min_translation_m (not a translation). Points in the OBJECT frame.
[[nodiscard]] double press_off_line_rad(const Pose& T_world_object_start, const Pose& T_world_object_end,
                                        const Eigen::Vector3d& press_object_m,
                                        const Eigen::Vector3d& com_object_m,
                                        const PressSlideLimits& limits = {});

/// Can one press make a slide that turns the object by at most turn_rad (its largest rotation
/// from the start) and drags it off_line_rad (press_off_line_rad; NaN: no translation)?
[[nodiscard]] bool press_can_slide(double turn_rad, double off_line_rad,
                                   const PressSlideLimits& limits = {});

// ---- Presses dragging an object on horizontal supports (quasi-static) -------------------------
// The object's bottom rests on flat supports (their contact regions, horizontal, in world xy);
// the supports' pressure is LINEAR over the union of the regions (a rigid object on an elastic
// foundation: holdfast verify's penalty contact), carrying the weight and the presses' normal
// forces with their moments (negative pressure clipped to 0, so an object near tipping is
// judged approximately). Moving with planar twist (v, omega), every support point slips and
// its kinetic friction mu p opposes its slip. The presses' tangential forces must balance the
// friction's force and moment (inertia neglected: slides are slow).

struct SupportRegion {
  std::vector<Eigen::Vector2d> corners_m;  ///< convex polygon, world xy, either orientation
  double mu = 0.0;
};

struct PressPush {
  Eigen::Vector2d point_m = Eigen::Vector2d::Zero();  ///< world xy
  double normal_force_N = 0.0;                        ///< pushing down
  double mu = 0.0;                                    ///< fingertip friction
};

/// The object's planar motion: velocity of the point `about_m` and the rate of turn about the
/// vertical (only the direction matters: friction does not depend on speed).
struct PlanarTwist {
  Eigen::Vector2d about_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  double omega_radps = 0.0;
};

/// The smallest share r of every press's friction (tangential force <= r mu F) with which the
/// presses balance the supports' friction of this twist (r <= 1: they can drag the object; the
/// two-press case solves the one free parameter exactly, by golden section on a convex
/// function). One press balances the moment only when the twist's friction has none about it:
/// r is +inf otherwise (1e-9 of the friction moment allowed). 0 for a twist that does not move
/// the object. +inf without presses or supports, or with more than two presses (not judged).
[[nodiscard]] double press_drag_load(const std::vector<SupportRegion>& supports, double weight_N,
                                     const Eigen::Vector2d& com_m,
                                     const std::vector<PressPush>& presses,
                                     const PlanarTwist& twist);

/// press_drag_load of presses at their full force (max_normal_force_N) dragging `object` from
/// T_world_object to T_world_object_next: the supports are those of `supports` under the object
/// at T_world_object (faces pointing down within 8 degrees), the plane the one normal to
/// gravity, the twist that of the centre of mass. 0 when a robot contact is not a press with a
/// point.
[[nodiscard]] double press_drag_load_between(const ObjectModel& object,
                                             const Eigen::Vector3d& gravity_world_mps2,
                                             const std::vector<EnvironmentContact>& supports,
                                             const std::vector<const RobotContact*>& presses,
                                             const Pose& T_world_object,
                                             const Pose& T_world_object_next);

}  // namespace holdfast
