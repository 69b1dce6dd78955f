#pragma once
// Synthetic candidate sets for tests and benchmarks of containment / FindStableConfigs / the
// operation graph, before real sampling exists: a board on a table at many overhangs, several
// grasp sites (edge pinches) and press sites (fingertips), both arms, two orientation classes
// (board upright and flipped), and a 28-operation stool-like task (20 cuts around the board's
// rim, 4 drills, 4 inserts) with an access rule (the tool must not be above the table region).
//
// Board: 0.60 x 0.40 x 0.02 m, 0.5 kg (foam board ~100 kg/m^3), COM at the object origin. Object
// faces in ObjectModel order (+x, -x, +y, -y, +z, -z); the table touches face 5 (-z, upright) or
// face 4 (+z, flipped). Regions: the face overlapping the table, shrunk by the overhangs beyond
// the table's edges along +u, -u, +v (steps of `overhang_step_m`).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "holdfast/model/object.hpp"
#include "holdfast/model/task.hpp"
#include "holdfast/plan/candidate.hpp"
#include "holdfast/plan/containment.hpp"

namespace holdfast::testing {

/// The paper's Eq. 2 and Def. 1: the corner friction model, under which a region subset is
/// contained. The library's default is the pressure model, whose containment needs equal
/// regions (containment.hpp); the tests of the paper's rule name it.
inline StabilitySettings paper_stability() {
  StabilitySettings s;
  s.friction_model = FrictionModel::corners;
  return s;
}
inline ContainmentSettings paper_containment() {
  ContainmentSettings s;
  s.friction_model = FrictionModel::corners;
  return s;
}

struct SyntheticBoard {
  std::vector<Candidate> candidates;
  std::vector<BoxFace> faces;  ///< object frame
  ObjectMass mass;
  std::vector<Operation> operations;
  std::vector<NodeSet> accessible;  ///< per operation, over candidates
};

struct SyntheticBoardSpec {
  int overhang_steps_u = 6;   ///< overhang values along +u: 0 .. steps-1 times the step
  int overhang_steps_v = 6;   ///< along +v
  int overhang_steps_nu = 2;  ///< along -u
  int overhang_steps_nv = 1;  ///< along -v
  double overhang_step_m = 0.04;
  int robot_choices = 14;     ///< how many robot contact choices per region (first ones of a list)
  bool flipped_class = true;  ///< also the board upside down (a second orientation class)
  /// A table corner: the board overhangs at most one of +u/-u and one of +v/-v.
  bool table_corner = true;
};

inline BoxFace synthetic_face(BoxSide side, const Eigen::Vector3d& n, const Eigen::Vector3d& c,
                              const Eigen::Vector3d& u, const Eigen::Vector3d& v, double hu,
                              double hv) {
  BoxFace f;
  f.box_index = 0;
  f.side = side;
  f.normal = n;
  f.centre_m = c;
  f.axis_u = u;
  f.axis_v = v;
  f.half_extents_m = Eigen::Vector2d(hu, hv);
  return f;
}

/// The six faces of a box of half sizes (a, b, c) at the origin, per object.hpp's conventions.
inline std::vector<BoxFace> synthetic_box_faces(double a, double b, double c) {
  using V = Eigen::Vector3d;
  return {synthetic_face(BoxSide::pos_x, V::UnitX(), V(a, 0, 0), V::UnitY(), V::UnitZ(), b, c),
          synthetic_face(BoxSide::neg_x, -V::UnitX(), V(-a, 0, 0), -V::UnitY(), V::UnitZ(), b, c),
          synthetic_face(BoxSide::pos_y, V::UnitY(), V(0, b, 0), -V::UnitX(), V::UnitZ(), a, c),
          synthetic_face(BoxSide::neg_y, -V::UnitY(), V(0, -b, 0), V::UnitX(), V::UnitZ(), a, c),
          synthetic_face(BoxSide::pos_z, V::UnitZ(), V(0, 0, c), V::UnitX(), V::UnitY(), a, b),
          synthetic_face(BoxSide::neg_z, -V::UnitZ(), V(0, 0, -c), V::UnitX(), -V::UnitY(), a, b)};
}

inline RobotContact synthetic_grasp(Arm arm, int site, const Eigen::Vector2d& xy, double c) {
  RobotContact r;
  r.arm = arm;
  r.kind = RobotContactKind::grasp;
  r.site = site;
  PointContact top, bottom;
  top.position_m = Eigen::Vector3d(xy.x(), xy.y(), c);
  top.normal = -Eigen::Vector3d::UnitZ();
  bottom.position_m = Eigen::Vector3d(xy.x(), xy.y(), -c);
  bottom.normal = Eigen::Vector3d::UnitZ();
  r.points_object = {top, bottom};
  r.max_normal_force_N = 30.0;
  r.mu = 0.8;
  return r;
}

inline RobotContact synthetic_press(Arm arm, int site, const Eigen::Vector3d& p,
                                    const Eigen::Vector3d& normal_into) {
  RobotContact r;
  r.arm = arm;
  r.kind = RobotContactKind::press;
  r.site = site;
  PointContact tip;
  tip.position_m = p;
  tip.normal = normal_into;
  r.points_object = {tip};
  r.max_normal_force_N = 20.0;
  r.mu = 0.6;
  return r;
}

/// Generates the set; size = classes x steps_u x steps_v x steps_nu x steps_nv x robot_choices
/// (regions narrower than 0.1 m are skipped).
inline SyntheticBoard make_synthetic_board(const SyntheticBoardSpec& spec) {
  const double a = 0.30, b = 0.20, c = 0.01;
  SyntheticBoard out;
  out.faces = synthetic_box_faces(a, b, c);
  out.mass = ObjectMass{0.5, Eigen::Vector3d::Zero(), 9.81};

  // Grasp sites (edge pinches, 1.5 cm inside the rim) and press sites on both big faces.
  const std::vector<Eigen::Vector2d> grasp_xy = {
      {-a + 0.015, 0.0}, {-a + 0.015, 0.12}, {-a + 0.015, -0.12}, {0.0, -b + 0.015},
      {0.15, -b + 0.015}, {-0.15, -b + 0.015}, {a - 0.015, -0.12}, {0.0, b - 0.015}};
  const std::vector<Eigen::Vector2d> press_xy = {{-0.2, 0.0}, {-0.1, -0.1}, {0.0, 0.0}, {0.1, 0.1}};

  for (int cls = 0; cls < (spec.flipped_class ? 2 : 1); ++cls) {
    const bool flipped = cls == 1;
    const int table_face = flipped ? 4 : 5;
    const BoxFace& tf = out.faces[static_cast<std::size_t>(table_face)];
    const Eigen::Vector3d gravity_dir = Eigen::Vector3d(0, 0, flipped ? 1.0 : -1.0);
    // Robot choices: none, single grasps, single presses (on the world-top face), pairs.
    std::vector<std::vector<RobotContact>> choices;
    choices.push_back({});
    const double top_z = flipped ? -c : c;
    const Eigen::Vector3d press_normal = Eigen::Vector3d(0, 0, flipped ? 1.0 : -1.0);
    const int press_base = flipped ? 100 : 0;
    std::vector<RobotContact> singles;
    for (std::size_t g = 0; g < grasp_xy.size(); ++g) {
      singles.push_back(synthetic_grasp(g % 2 == 0 ? Arm::left : Arm::right, static_cast<int>(g),
                                        grasp_xy[g], c));
    }
    for (std::size_t p = 0; p < press_xy.size(); ++p) {
      singles.push_back(synthetic_press(p % 2 == 0 ? Arm::right : Arm::left,
                                        press_base + static_cast<int>(p),
                                        Eigen::Vector3d(press_xy[p].x(), press_xy[p].y(), top_z),
                                        press_normal));
    }
    for (const RobotContact& s : singles) choices.push_back({s});
    for (std::size_t i = 0; i < singles.size(); ++i) {
      for (std::size_t j = i + 1; j < singles.size(); ++j) {
        if (singles[i].arm == singles[j].arm) continue;
        choices.push_back({singles[i], singles[j]});
      }
    }
    // A fixed shuffle (seed 42) so that any prefix mixes grasps, presses and pairs.
    std::mt19937_64 shuffle_rng(42);
    std::shuffle(choices.begin() + 1, choices.end(), shuffle_rng);
    const int n_choices = std::min<int>(spec.robot_choices, static_cast<int>(choices.size()));

    for (int iu = 0; iu < spec.overhang_steps_u; ++iu) {
      for (int iv = 0; iv < spec.overhang_steps_v; ++iv) {
        for (int inu = 0; inu < spec.overhang_steps_nu; ++inu) {
        for (int inv = 0; inv < spec.overhang_steps_nv; ++inv) {
          if (spec.table_corner && ((iu > 0 && inu > 0) || (iv > 0 && inv > 0))) continue;
          const double hu = tf.half_extents_m.x(), hv = tf.half_extents_m.y();
          const double u_hi = hu - iu * spec.overhang_step_m;
          const double u_lo = -hu + inu * spec.overhang_step_m;
          const double v_hi = hv - iv * spec.overhang_step_m;
          const double v_lo = -hv + inv * spec.overhang_step_m;
          if (u_hi - u_lo < 0.1 || v_hi - v_lo < 0.1) continue;
          EnvironmentContact env;
          env.support_face = 0;
          env.object_face = table_face;
          env.region_face_m = {{u_lo, v_lo}, {u_hi, v_lo}, {u_hi, v_hi}, {u_lo, v_hi}};
          env.mu = 0.5;
          env.material = "foam/wood";
          for (int k = 0; k < n_choices; ++k) {
            Candidate q;
            q.profile.environment = {env};
            q.profile.robot = choices[static_cast<std::size_t>(k)];
            q.profile.gravity_dir_object = gravity_dir;
            const Eigen::Vector3d t(0.7 + (iu - inu) * spec.overhang_step_m,
                                    (iv - inv) * spec.overhang_step_m, 0.01);
            q.T_world_object = Pose::Identity();
            if (flipped) q.T_world_object.linear() = rotation_from_rpy(Eigen::Vector3d(M_PI, 0, 0));
            q.T_world_object.translation() = t;
            out.candidates.push_back(q);
          }
        }
        }
      }
    }
  }

  // The task, in the object frame: tool frames on face +z with z into the object (-z).
  auto tool_at = [c](double x, double y, double yaw) {
    Pose T = Pose::Identity();
    T.linear() = rotation_from_rpy(Eigen::Vector3d(M_PI, 0, yaw));  // z -> -z
    T.translation() = Eigen::Vector3d(x, y, c);
    return T;
  };
  // 20 cuts around a 0.48 x 0.30 rectangle near the rim (45 N: 30 N along the cut, 33.5 N in).
  const double rx = 0.24, ry = 0.15;
  const std::vector<Eigen::Vector2d> corners = {{-rx, -ry}, {rx, -ry}, {rx, ry}, {-rx, ry}};
  const double perimeter = 4 * (rx + ry);
  for (int k = 0; k < 20; ++k) {
    double s = (k + 0.5) * perimeter / 20;
    int side = 0;
    double lens[4] = {2 * rx, 2 * ry, 2 * rx, 2 * ry};
    while (s > lens[side]) s -= lens[side++];
    const Eigen::Vector2d p0 = corners[static_cast<std::size_t>(side)];
    const Eigen::Vector2d p1 = corners[static_cast<std::size_t>((side + 1) % 4)];
    const Eigen::Vector2d dir = (p1 - p0).normalized();
    const Eigen::Vector2d p = p0 + s * dir;
    Operation op;
    op.kind = OperationKind::cut;
    op.T_object_tool = tool_at(p.x(), p.y(), 0.0);
    // Tool x must be the cutting direction in the object frame: rotation about tool z.
    const Eigen::Vector3d x_obj(dir.x(), dir.y(), 0.0);
    const Eigen::Vector3d z_obj(0, 0, -1);
    Eigen::Matrix3d R;
    R.col(0) = x_obj;
    R.col(2) = z_obj;
    R.col(1) = z_obj.cross(x_obj);
    op.T_object_tool.linear() = R;
    op.wrench_tool.force_N = Eigen::Vector3d(30.0, 0.0, 33.5);
    op.tool_radius_m = 0.01;
    out.operations.push_back(op);
  }
  const std::vector<Eigen::Vector2d> holes = {{-0.18, -0.14}, {0.18, -0.14}, {0.18, 0.14}, {-0.18, 0.14}};
  for (int kind = 0; kind < 2; ++kind) {
    for (const Eigen::Vector2d& h : holes) {
      Operation op;
      op.kind = kind == 0 ? OperationKind::drill : OperationKind::insert;
      op.T_object_tool = tool_at(h.x(), h.y(), 0.0);
      op.wrench_tool.force_N = Eigen::Vector3d(0.0, 0.0, kind == 0 ? 20.0 : 16.0);
      op.wrench_tool.torque_Nm = Eigen::Vector3d(0.0, 0.0, kind == 0 ? 0.3 : 0.0);
      op.tool_radius_m = 0.01;
      out.operations.push_back(op);
    }
  }

  // Access: the tool passes through the board, so its point must not lie over the table region
  // (1 cm margin), nor within 3 cm of a gripper contact.
  const int n = static_cast<int>(out.candidates.size());
  for (const Operation& op : out.operations) {
    NodeSet acc(n);
    const Eigen::Vector3d p = op.T_object_tool.translation();
    for (int i = 0; i < n; ++i) {
      const Candidate& q = out.candidates[static_cast<std::size_t>(i)];
      bool ok = true;
      for (const EnvironmentContact& e : q.profile.environment) {
        const BoxFace& f = out.faces[static_cast<std::size_t>(e.object_face)];
        const Eigen::Vector2d uv((p - f.centre_m).dot(f.axis_u), (p - f.centre_m).dot(f.axis_v));
        const Eigen::Vector2d lo = e.region_face_m[0], hi = e.region_face_m[2];
        if (uv.x() > lo.x() - 0.01 && uv.x() < hi.x() + 0.01 && uv.y() > lo.y() - 0.01 &&
            uv.y() < hi.y() + 0.01) {
          ok = false;
        }
      }
      for (const RobotContact& r : q.profile.robot) {
        for (const PointContact& pc : r.points_object) {
          if ((pc.position_m - p).head<2>().norm() < 0.03) ok = false;
        }
      }
      if (ok) acc.set(i);
    }
    out.accessible.push_back(std::move(acc));
  }
  return out;
}

/// A spec giving about `target` candidates (two orientation classes, a table corner): 1200 at
/// 1172, 20332 at 20000.
inline SyntheticBoardSpec synthetic_spec_for(int target) {
  SyntheticBoardSpec s;
  if (target <= 2000) {
    s.overhang_step_m = 0.04;
    s.overhang_steps_u = 4;   // 0 .. 0.12 m
    s.overhang_steps_nu = 3;  // 0 .. 0.08 m
    s.overhang_steps_v = 3;
    s.overhang_steps_nv = 3;
  } else {
    s.overhang_step_m = 0.01;
    s.overhang_steps_u = 15;  // 0 .. 0.14 m
    s.overhang_steps_nu = 9;  // 0 .. 0.08 m
    s.overhang_steps_v = 9;
    s.overhang_steps_nv = 9;
  }
  const int regions = 2 * (s.overhang_steps_u + s.overhang_steps_nu - 1) *
                      (s.overhang_steps_v + s.overhang_steps_nv - 1);
  s.robot_choices = std::max(1, (target + regions / 2) / regions);
  return s;
}

}  // namespace holdfast::testing
