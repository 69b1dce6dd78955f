#pragma once
// Helpers shared by the view module's sources (not installed).

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "holdfast/model/object.hpp"
#include "holdfast/plan/plan.hpp"

namespace holdfast::detail {

/// The region's vertices in the world: object face coordinates -> object frame -> world.
/// Throws std::invalid_argument when contact.object_face is not a face of `object`.
std::vector<Eigen::Vector3d> region_world(const EnvironmentContact& contact, const ObjectModel& object,
                                          const Pose& T_world_object);
/// The same in the object frame.
std::vector<Eigen::Vector3d> region_object(const EnvironmentContact& contact, const ObjectModel& object);

/// The first segment held by configuration k, or nullptr.
const PlanSegment* segment_of(const Plan& plan, int k);

/// Colours: left arm blue, right arm red; one per operation kind; one per configuration.
std::string arm_colour(Arm arm);
std::string kind_colour(OperationKind kind);
std::string configuration_colour(int k);

/// "1.23", or "n/a" for a non-finite margin.
std::string margin_text(double margin);

/// Implemented by the generated viewer_template.cpp (viewer/build.mjs) or by the stub when the
/// viewer is not built.
bool viewer_available();
std::string_view viewer_template();

}  // namespace holdfast::detail
