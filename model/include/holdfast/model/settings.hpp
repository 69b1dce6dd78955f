#pragma once
// The settings of each planning component, as plain structs with their defaults in the struct.
// A scene file's `settings:` section sets them (docs/scene-format.md); the loader validates
// them once; reports print them, so a result says what produced it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace holdfast {

/// How the friction of a planar contact patch (an environmental region, a grasp pad) is
/// modelled in Eq. 2 (issue 10; plan/src/stability.cpp "Patch friction").
///   corners: the paper's model. Each corner of the patch is a point contact whose normal AND
///            friction force act at the corner: exact for a rigid patch, but it lets the solver
///            put the normal force at far corners, so the twisting (torsional) friction moment
///            reaches mu N R_corner.
///   patch:   the normal force stays at the corners (tipping, translation friction mu N
///            unchanged); each corner's friction force acts at centroid + s (corner - centroid),
///            s = (mean distance of the patch's AREA from its centroid) / (mean distance of its
///            corners), so pure twisting is resisted up to mu N r_mean, as by a uniformly
///            pressed compliant patch. Containment must then require equal regions
///            (plan/src/containment.cpp).
///   twist:   the corners' normal and friction forces act at the corners (tipping, translation
///            and off-centre friction as the corner model), and each patch's twisting moment
///            about its centroid c is bounded by sum_i mu s |r_i - c| N_i (s as above; mu N r_mean
///            for a uniformly pressed patch): two linear rows per patch. The same containment
///            rule as `patch`.
///   pressure: the patch model about each patch's pressure centre P (the centre of its normal
///            forces in the margin's distribution) instead of its centroid: friction points
///            P + s_P (corner - P), s_P from the patch's part symmetric about P, iterated from
///            the corner model's distribution until P settles (gravity alone: the distribution
///            holding the most weight). A push through P keeps the corner model's sliding
///            margin; twisting about P is resisted as by a compliant patch pressed around P.
///            The default (its verdicts agree with the simulated physics, issue 10); up to 9
///            margin LPs per check, the same containment rule as `patch`.
enum class FrictionModel { corners, patch, twist, pressure };
std::string_view to_string(FrictionModel model);
std::optional<FrictionModel> friction_model_from_string(std::string_view text);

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
  /// Friction of contact patches (points sharing a PointContact::patch). The default, pressure,
  /// is the model whose verdicts agree with the simulated physics (issue 10); corners is the
  /// paper's (`holdfast bench` reproduces Tables I-III with it). Problems without patches
  /// (points given one by one, `holdfast check-stability`) are the same under every model.
  FrictionModel friction_model = FrictionModel::pressure;
  /// The margin the planner asks of a configuration for each operation it covers (the columns
  /// of the operation graph, plan_stable_sequence: Alg. 1's search and the baseline alike): Eq. 2
  /// must hold with the operation's wrench scaled by it. 1 is the paper's verdict; the default
  /// 1.1 is a safety factor for what the QP does not model: within 0.1 of margin 1 the QP's and
  /// holdfast verify's simulated verdicts part (issue 10), so the plans rest only on verdicts
  /// away from it (docs/scene-format.md has what it changed on the example plans).
  /// check_stability ignores it (it reports the margin of the wrench as given). Finite, >= 1.
  double required_margin = 1.1;
  /// The factor on the object's effective weight (its weight and a carry's inertia) that the
  /// grasps alone must hold wherever nothing else touches it: the lifts and carries of the
  /// configuration changes (the planner's ManipulationSettings::carry_margin, taken from here
  /// unless PlannerOptions::carry_margin overrides it). check_stability ignores it. Finite, >= 1.
  double carry_margin = 1.1;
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
