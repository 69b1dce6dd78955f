// A necessary condition for an arm to reach a tip pose, from the chain's rigid offsets alone
// (the sampler's reach pre-filter before IK; see ArmReachBound in sampler.hpp).

#include <algorithm>
#include <cmath>
#include <limits>

#include "holdfast/plan/sampler.hpp"

namespace holdfast {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Distance from x to the circle (centre c, unit normal n, radius rho).
double distance_to_circle(const Eigen::Vector3d& x, const Eigen::Vector3d& c,
                          const Eigen::Vector3d& n, double rho) {
  const Eigen::Vector3d d = x - c;
  const double h = d.dot(n);
  const double r = (d - h * n).norm();
  return std::hypot(r - rho, h);
}

}  // namespace

ArmReachBound make_arm_reach_bound(const ArmChain& arm) {
  ArmReachBound b;
  // Joint i's frame before its rotation: J_i = T_pre[0] M_0 T_pre[1] ... T_pre[i].
  const Pose& J0 = arm.T_pre[0];
  const Eigen::Vector3d a0 = (J0.linear() * arm.axis[0]).normalized();
  const Eigen::Vector3d t1 = J0.linear() * arm.T_pre[1].translation();  // p1 - p0 at q0 = 0
  // M_0 turns t1 about a0: p1 runs on a circle around the s0 axis.
  b.shoulder_normal = a0;
  b.shoulder_centre_m = J0.translation() + a0 * a0.dot(t1);
  b.shoulder_radius_m = (t1 - a0 * a0.dot(t1)).norm();
  // |p5 - p1| <= sum of the rigid offsets between them (triangle inequality).
  b.upper_chain_m = 0.0;
  for (int i = 2; i <= 5; ++i) b.upper_chain_m += arm.T_pre[static_cast<std::size_t>(i)].translation().norm();
  // From the tip: J6 after its rotation = T_tip T_post^-1, so p6 and the w2 axis are fixed by
  // the tip pose; p5 = p6 - R_J6before R_pre6^T t6 runs on a circle around the w2 axis as q6 turns.
  b.T_tip_j6 = arm.T_post.inverse();
  const Eigen::Vector3d a6 = arm.axis[6].normalized();
  const Eigen::Vector3d v = arm.T_pre[6].linear().transpose() * arm.T_pre[6].translation();
  b.wrist_axis_j6 = a6;
  b.wrist_centre_j6_m = -a6 * a6.dot(v);
  const Eigen::Vector3d v_perp = v - a6 * a6.dot(v);
  b.wrist_radius_m = v_perp.norm();
  b.wrist_e1_j6 = b.wrist_radius_m > 0.0 ? Eigen::Vector3d(-v_perp / b.wrist_radius_m)
                                         : Eigen::Vector3d(a6.unitOrthogonal());
  return b;
}

double arm_reach_excess_m(const ArmReachBound& bound, const Pose& T_world_tip) {
  const Pose J6 = T_world_tip * bound.T_tip_j6;
  const Eigen::Vector3d a6 = J6.linear() * bound.wrist_axis_j6;
  const Eigen::Vector3d c5 = J6 * bound.wrist_centre_j6_m;
  const Eigen::Vector3d e1 = J6.linear() * bound.wrist_e1_j6;
  const Eigen::Vector3d e2 = a6.cross(e1);
  const double rho5 = bound.wrist_radius_m;
  // On Baxter w1 lies on the w2 axis (rho5 = 0): the circle is a point, one sample is exact.
  const int kSamples = rho5 > 0.0 ? 64 : 1;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kSamples; ++k) {
    const double th = 2.0 * kPi * k / kSamples;
    const Eigen::Vector3d p5 = c5 + rho5 * (std::cos(th) * e1 + std::sin(th) * e2);
    best = std::min(best, distance_to_circle(p5, bound.shoulder_centre_m, bound.shoulder_normal,
                                             bound.shoulder_radius_m));
  }
  // Every point of the wrist circle lies within rho5 * pi / kSamples of a sample, and the
  // distance to the shoulder circle is 1-Lipschitz: a lower bound of the true minimum.
  const double min_distance = best - rho5 * kPi / kSamples;
  return min_distance - bound.upper_chain_m;
}

}  // namespace holdfast
