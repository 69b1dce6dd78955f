#include "holdfast/plan/plan.hpp"

namespace holdfast {

const char* to_string(StepKind kind) {
  switch (kind) {
    case StepKind::release: return "release";
    case StepKind::transit: return "transit";
    case StepKind::grasp: return "grasp";
    case StepKind::press: return "press";
    case StepKind::transfer: return "transfer";
  }
  return "unknown";
}

double step_duration_s(const TrajectoryStep& step) {
  return step.points.empty() ? 0.0 : step.points.back().t_s;
}

}  // namespace holdfast
