#pragma once
// PhysicsScene parts from the scene model's ObjectModel and EnvironmentModel.

#include <vector>

#include <holdfast/execute/physics_scene.hpp>
#include <holdfast/model/environment.hpp>
#include <holdfast/model/object.hpp>

namespace holdfast {

/// The object as a free body at T_world_object, at rest. The material's single coefficient mu
/// becomes mu_static; mu_dynamic = dynamic_over_static * mu (1: plain regularized Coulomb, the
/// law of the static check; < 1 adds a Stribeck drop once sliding).
/// Throws std::invalid_argument if a shape is not a box or dynamic_over_static is not in (0, 1].
[[nodiscard]] PhysicsObject physics_object_from(const ObjectModel& object, const Pose& T_world_object,
                                                double dynamic_over_static = 1.0);

/// Every box of every structure as a fixed support (named STRUCTURE/BOX), with its material.
[[nodiscard]] std::vector<PhysicsSupport> physics_supports_from(const EnvironmentModel& environment,
                                                                double dynamic_over_static = 1.0);

/// Object + supports + the environment's gravity; no pads, no loads.
[[nodiscard]] PhysicsScene physics_scene_from(const ObjectModel& object, const Pose& T_world_object,
                                              const EnvironmentModel& environment,
                                              double dynamic_over_static = 1.0);

}  // namespace holdfast
