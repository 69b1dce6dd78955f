#pragma once
// Library-side mirrors of holdfast's four DDS topics (dds/idl/holdfast.idl). These are plain
// C++ values that callers fill and read; the IDL structs that Cyclone serializes never leave
// dds/src (conversion in ONE file: dds/src/conversion.cpp). When plan/ and execute/ have their
// own Plan and execution-state types, the conversion from them lands in that same file.
//
// Units and frames are in the names (see the IDL header comment). Joint vectors are Baxter's 7
// arm joints in URDF order. Poses are holdfast::Pose (T_a_b: frame b in frame a); on the wire a
// pose is position + unit quaternion (x, y, z, w), so only rigid transforms survive a round trip.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "holdfast/model/geometry.hpp"

namespace holdfast::dds {

/// Longest request id the wire format carries (IDL: string<64>). Longer ids are rejected.
inline constexpr std::size_t kMaxRequestIdLength = 64;

using JointVector = std::array<double, 7>;

struct Twist {
  Eigen::Vector3d linear_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_radps = Eigen::Vector3d::Zero();
};

enum class Strategy : std::uint8_t { kContainment, kNaive };

/// What `holdfast plan` takes on its command line, as carried by PlanRequest and Plan.
struct PlanSettingsMessage {
  Strategy strategy = Strategy::kContainment;
  double resolution = 0.0;       // sampling resolution; 0 = the scene's default
  std::uint64_t seed = 1;
  bool verify = false;           // run the dynamic check and stream ExecutionState
  double state_rate_hz = 100.0;  // ExecutionState samples per simulated second (0: every step)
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

enum class ContactKind : std::uint8_t { kEnvironment, kGrasp, kPress };
enum class Arm : std::uint8_t { kNone, kLeft, kRight };
enum class GripperMode : std::uint8_t { kOpen, kGrasp, kPress };

struct ContactMessage {
  ContactKind kind = ContactKind::kEnvironment;
  Arm arm = Arm::kNone;  // kNone for an environmental contact
  std::string site;      // support face or gripper site name
  std::vector<Eigen::Vector3d> region_object_m;  // convex contact polygon, object frame
};

struct ConfigurationMessage {
  JointVector left_rad{};
  JointVector right_rad{};
  GripperMode left_gripper = GripperMode::kOpen;
  GripperMode right_gripper = GripperMode::kOpen;
  Pose T_world_object = Pose::Identity();
  std::vector<ContactMessage> contacts;
};

/// Configuration `configuration` covers operations first_operation..last_operation (inclusive);
/// margins[k] is its stability margin for operation first_operation + k.
struct SegmentMessage {
  std::uint32_t configuration = 0;
  std::uint32_t first_operation = 0;
  std::uint32_t last_operation = 0;
  std::vector<double> margins;
};

enum class StepKind : std::uint8_t { kRelease, kTransit, kGrasp, kPress, kTransfer };

struct TrajectoryPointMessage {
  double t_s = 0.0;
  JointVector left_rad{};
  JointVector right_rad{};
  double left_gripper_opening_m = 0.0;
  double right_gripper_opening_m = 0.0;
  Pose T_world_object = Pose::Identity();
};

struct StepMessage {
  StepKind kind = StepKind::kTransit;
  std::vector<TrajectoryPointMessage> points;
};

struct TrajectoryMessage {
  std::uint32_t from_configuration = 0;
  std::uint32_t to_configuration = 0;
  std::vector<StepMessage> steps;
};

enum class OperationKind : std::uint8_t { kDrill, kCut, kInsert, kOther };

struct OperationMessage {
  OperationKind kind = OperationKind::kOther;
  std::string label;
  Wrench wrench_tool;                    // tool frame (Eq. 1)
  Pose T_object_tool = Pose::Identity();
};

struct StageTimeMessage {
  std::string stage;
  double seconds = 0.0;
};

struct PlanStatisticsMessage {
  std::uint64_t candidates = 0;
  std::uint64_t configuration_changes = 0;
  std::uint64_t stability_solves = 0;
  std::uint64_t removed_edges = 0;  // changes that could not be planned (Alg. 1)
  std::vector<StageTimeMessage> stage_times;
};

/// What plan.json holds (issue 6), keyed by request_id.
struct PlanMessage {
  std::string request_id;
  std::uint32_t schema_version = 1;
  std::string scene;
  PlanSettingsMessage settings;
  std::vector<ConfigurationMessage> configurations;
  std::vector<SegmentMessage> segments;
  std::vector<TrajectoryMessage> trajectories;
  std::vector<OperationMessage> operations;
  PlanStatisticsMessage statistics;
};

}  // namespace holdfast::dds
