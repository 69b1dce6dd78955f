#pragma once
// Library-side values of holdfast's four DDS topics (dds/idl/holdfast.idl). The IDL structs that
// Cyclone serializes never leave dds/src; the conversion is ONE file, dds/src/conversion.cpp.
//
//  - PlanMessage carries the library's own holdfast::Plan (plan/plan.hpp) under a request id:
//    the IDL Plan mirrors it field for field, so a plan survives the wire (poses to ~1e-15).
//  - ExecutionStateMessage is one holdfast::ExecutionSample (execute/plan_verify.hpp) with the
//    request id and a sample index; to_message()/to_sample() below convert. It stays a separate
//    fixed-size value so the state stream's hot path does not allocate.
//  - PlanRequestMessage / PlanStatusMessage have no library counterpart.
//
// Units and frames are in the names (see the IDL header comment). Joint vectors are Baxter's 7
// arm joints in URDF order. Poses are holdfast::Pose (T_a_b: frame b in frame a); on the wire a
// pose is position + unit quaternion (x, y, z, w), so only rigid transforms survive a round trip.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "holdfast/model/geometry.hpp"
#include "holdfast/plan/plan.hpp"

namespace holdfast {
struct ExecutionSample;  // execute/plan_verify.hpp; include it to call to_message / to_sample
}

namespace holdfast::dds {

/// Longest request id the wire format carries (IDL: string<64>). Longer ids are rejected.
inline constexpr std::size_t kMaxRequestIdLength = 64;

using JointVector = std::array<double, 7>;

struct Twist {
  Eigen::Vector3d linear_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_radps = Eigen::Vector3d::Zero();
};

enum class Strategy : std::uint8_t { kContainment, kNaive };

/// What `holdfast plan` takes on its command line, as a PlanRequest carries it.
struct PlanSettingsMessage {
  Strategy strategy = Strategy::kContainment;
  std::string resolution;              // "coarse", "medium", "fine"; empty = the scene's own
  std::uint32_t target_count = 0;      // |Q_s| (--candidates); 0 = the resolution's own
  std::optional<std::uint64_t> seed;   // nullopt = the scene's settings.sampler.seed
  bool verify = false;                 // run the dynamic check and stream ExecutionState
  double state_rate_hz = 100.0;        // ExecutionState samples per simulated second
  double force_scale = 1.0;            // multiplies every operation wrench in the check
  std::optional<double> required_margin;  // nullopt = the scene's settings.stability.required_margin
  std::optional<double> carry_margin;     // nullopt = the scene's settings.stability.carry_margin
  std::optional<std::uint32_t> max_removed_links;  // nullopt = holdfast plan's default (200)
  std::optional<double> time_budget_s;             // nullopt = no wall-clock budget
};

/// A client's request: exactly one of scene_name (a shipped example) or scene_yaml (inline).
struct PlanRequestMessage {
  std::string request_id;
  std::string scene_name;
  std::string scene_yaml;
  PlanSettingsMessage settings;
};

enum class PlanState : std::uint8_t { kQueued, kRunning, kDone, kFailed };

struct PlanStatusMessage {
  std::string request_id;
  std::string stage;      // "sample", "graph", "search", "motion", "verify", ...
  double progress = 0.0;  // of the current stage, 0..1
  PlanState state = PlanState::kQueued;
  std::string message;    // the error text when state == kFailed
};

enum class Verdict : std::uint8_t { kPending, kStable, kUnstable };

/// One sample of the dynamic check's state stream. Fixed size apart from request_id, so
/// holdfast's conversion reuses storage when writing and taking it (no allocation on holdfast's
/// side once request_id's capacity suffices).
struct ExecutionStateMessage {
  std::string request_id;
  std::uint64_t sample_index = 0;  // 0, 1, 2, ... per request
  double sim_time_s = 0.0;
  JointVector left_position_rad{};
  JointVector left_velocity_radps{};
  JointVector right_position_rad{};
  JointVector right_velocity_radps{};
  double left_gripper_opening_m = 0.0;
  double right_gripper_opening_m = 0.0;
  Pose T_world_object = Pose::Identity();
  Twist twist_world_object;  // object COM velocity, world frame
  std::int32_t configuration = -1;  // active configuration index, -1 during a trajectory
  std::int32_t operation = -1;      // active operation index, -1 when none
  double drift_translation_m = 0.0;
  double drift_rotation_rad = 0.0;
  Verdict verdict = Verdict::kPending;
};

/// A plan (holdfast::Plan, what plan.json holds) keyed by the request it answers.
struct PlanMessage {
  std::string request_id;
  Plan plan;
};

/// Fills `out` from a sample of the dynamic check, leaving out.request_id and out.sample_index
/// as they are (the caller numbers the stream). Does not allocate.
void to_message(const ExecutionSample& sample, ExecutionStateMessage& out);
/// The sample an ExecutionState carries (request_id and sample_index dropped).
void to_sample(const ExecutionStateMessage& message, ExecutionSample& out);

}  // namespace holdfast::dds
