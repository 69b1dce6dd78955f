#include "holdfast/plan/slide_path.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

#include "ompl_seeded.hpp"

namespace holdfast {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const char* field, double value, const char* need) {
  if (!ok)
    throw std::invalid_argument(std::string("SlidePathSettings.") + field + ": expected " + need +
                                ", got " + std::to_string(value));
}

// The start frame of the plane: e1, e2 span it, up is its normal.
struct PlaneFrame {
  Pose T_start;
  Eigen::Vector3d up, e1, e2;
  double yaw_weight;

  Pose pose(double u, double v, double scaled_yaw) const {
    Pose T = T_start;
    T.translation() += u * e1 + v * e2;
    T.linear() = Eigen::AngleAxisd(scaled_yaw / yaw_weight, up).toRotationMatrix() * T_start.linear();
    return T;
  }
};

class Validity final : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const PlaneFrame& frame,
           const std::function<bool(const Pose&)>& valid)
      : ob::StateValidityChecker(si), frame_(frame), valid_(valid) {}
  bool isValid(const ob::State* state) const override {
    const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    if (!si_->satisfiesBounds(state)) return false;
    ++checks;
    return valid_(frame_.pose(s->values[0], s->values[1], s->values[2]));
  }

  mutable long long checks = 0;

 private:
  const PlaneFrame& frame_;
  const std::function<bool(const Pose&)>& valid_;
};

}  // namespace

SlidePathResult plan_slide_path(const Pose& T_start, const Pose& T_goal, const Eigen::Vector3d& up_world,
                                const std::function<bool(const Pose&)>& valid,
                                const SlidePathSettings& settings) {
  require(settings.planning_time_s > 0.0, "planning_time_s", settings.planning_time_s, "> 0");
  require(settings.max_checks >= 1, "max_checks", static_cast<double>(settings.max_checks), ">= 1");
  require(settings.bounds_margin_m >= 0.0, "bounds_margin_m", settings.bounds_margin_m, ">= 0");
  require(settings.yaw_weight_m_per_rad > 0.0, "yaw_weight_m_per_rad", settings.yaw_weight_m_per_rad, "> 0");
  require(settings.range_m > 0.0, "range_m", settings.range_m, "> 0");
  require(settings.check_step_m > 0.0, "check_step_m", settings.check_step_m, "> 0");
  require(settings.simplify_rounds >= 0, "simplify_rounds", settings.simplify_rounds, ">= 0");
  if (!(up_world.norm() > 0.0)) throw std::invalid_argument("plan_slide_path: up_world is zero");
  PlaneFrame frame{T_start, up_world.normalized(), {}, {}, settings.yaw_weight_m_per_rad};
  frame.e1 = frame.up.unitOrthogonal();
  frame.e2 = frame.up.cross(frame.e1);
  // Goal in plane coordinates: same height and the same orientation up to a turn about `up`.
  const Eigen::Vector3d d = T_goal.translation() - T_start.translation();
  const Eigen::Matrix3d R_turn = T_goal.linear() * T_start.linear().transpose();
  if (std::abs(d.dot(frame.up)) > 1e-6 || (R_turn * frame.up - frame.up).norm() > 1e-6)
    throw std::invalid_argument("plan_slide_path: the goal is not on the start's support plane "
                                "with the same orientation w.r.t. up_world");
  const Eigen::Vector3d e1_turned = R_turn * frame.e1;
  const double yaw_goal = std::atan2(e1_turned.dot(frame.e2), e1_turned.dot(frame.e1));
  const double w = settings.yaw_weight_m_per_rad;
  const double goal[3] = {d.dot(frame.e1), d.dot(frame.e2), w * yaw_goal};

  SlidePathResult result;
  const auto pose_of = [&](const double* x) { return frame.pose(x[0], x[1], x[2]); };
  if (!valid(T_start)) {
    result.message = "the start pose is not valid";
    return result;
  }
  if (!valid(T_goal)) {
    result.message = "the goal pose is not valid";
    return result;
  }
  detail::quiet_ompl_once();
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 2; ++i) {
    bounds.setLow(static_cast<unsigned>(i), std::min(0.0, goal[i]) - settings.bounds_margin_m);
    bounds.setHigh(static_cast<unsigned>(i), std::max(0.0, goal[i]) + settings.bounds_margin_m);
  }
  bounds.setLow(2, std::min(0.0, goal[2]) - w * kPi / 2.0);
  bounds.setHigh(2, std::max(0.0, goal[2]) + w * kPi / 2.0);
  space->setBounds(bounds);
  std::mt19937_64 seeder(settings.seed);
  const auto next_seed = [&seeder] { return static_cast<std::uint_fast32_t>(seeder() & 0xffffffffu); };
  const std::uint_fast32_t sampler_seed = next_seed();
  space->setStateSamplerAllocator([sampler_seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<detail::SeededSampler>(s, sampler_seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto validity = std::make_shared<Validity>(si, frame, valid);
  si->setStateValidityChecker(validity);
  si->setStateValidityCheckingResolution(settings.check_step_m / space->getMaximumExtent());
  si->setup();
  ob::ScopedState<ob::RealVectorStateSpace> start(space), target(space);
  for (int i = 0; i < 3; ++i) {
    start->values[i] = 0.0;
    target->values[i] = goal[i];
  }
  og::PathGeometric path(si);
  if (si->checkMotion(start.get(), target.get())) {
    path.append(start.get());
    path.append(target.get());
  } else {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, target);
    auto planner = std::make_shared<detail::SeededRRTConnect>(si, next_seed());
    planner->setRange(settings.range_m);
    planner->setProblemDefinition(pdef);
    // Stops after max_checks validity tests (deterministic) or planning_time_s (a safety net).
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(settings.planning_time_s);
    const ob::PlannerStatus status = planner->solve(ob::PlannerTerminationCondition([&] {
      return validity->checks >= settings.max_checks || std::chrono::steady_clock::now() >= deadline;
    }));
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      result.message = "no slide path within " + std::to_string(settings.max_checks) +
                       " pose checks or " + std::to_string(settings.planning_time_s) + " s (" +
                       status.asString() + ")";
      return result;
    }
    path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    detail::SeededSimplifier simplifier(si, next_seed());
    for (int round = 0; round < settings.simplify_rounds; ++round) {
      bool changed = simplifier.reduceVertices(path);
      changed = simplifier.shortcutPath(path) || changed;
      if (!changed) break;
    }
  }
  result.length_m = path.length();
  for (std::size_t i = 0; i < path.getStateCount(); ++i)
    result.poses.push_back(pose_of(path.getState(i)->as<ob::RealVectorStateSpace::StateType>()->values));
  result.poses.front() = T_start;
  result.poses.back() = T_goal;
  result.found = true;
  return result;
}

}  // namespace holdfast
