#pragma once
// The settings of each planning component, as plain structs with their defaults in the struct.
// A scene file's `settings:` section sets them (docs/scene-format.md); the loader validates
// them once; reports print them, so a result says what produced it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace holdfast {

/// Stability checking (Eq. 2).
struct StabilitySettings {
  /// Edges of the inscribed friction pyramid (k >= 3). Inscribed: every pyramid force is inside
  /// the true cone, so "stable" under the pyramid implies stable under the cone.
  int friction_edges = 8;
  /// Equilibrium residual accepted as zero, relative to the largest wrench/limit in the problem
  /// (torques are divided by the problem's length scale first).
  double feasibility_tolerance = 1e-9;
  /// Pivot / optimality tolerance of the dense solvers (relative).
  double solver_tolerance = 1e-12;
  /// Iteration cap of each dense solve, as a multiple of the number of columns.
  int max_iterations_factor = 10;
};

/// How densely candidate configurations Q_s are sampled (Alg. 1, line 1).
enum class SamplerResolution { coarse, medium, fine };
std::string_view to_string(SamplerResolution resolution);
std::optional<SamplerResolution> sampler_resolution_from_string(std::string_view text);

struct SamplerSettings {
  SamplerResolution resolution = SamplerResolution::medium;
  std::uint64_t seed = 1;  ///< seeds the sampler's std::mt19937_64
};

/// Every planner setting the scene file may give (`settings:`); unknown keys are errors.
struct PlannerSettings {
  StabilitySettings stability;
  SamplerSettings sampler;
};

}  // namespace holdfast
