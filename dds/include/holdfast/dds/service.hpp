#pragma once
// The planning service behind `holdfast serve` (issue 7): it takes PlanRequests one at a time in
// arrival order, validates them and loads their scene (resolve_request), plans (Alg. 1, through
// the PlanFunction it is given: plan_task in the program), publishes the Plan (latched),
// optionally runs the dynamic check (VerifyFunction: verify_plan in the program) streaming
// ExecutionState, and reports progress and the outcome on PlanStatus. A malformed request, an
// impossible task or a failing planner is answered with a PLAN_FAILED status naming the key and
// value; the service keeps serving.
//
// The planner and the check are injected so that dds does not link execute's Simbody and so
// that tests can serve hand-built plans.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "holdfast/dds/messages.hpp"
#include "holdfast/dds/participant.hpp"
#include "holdfast/model/scene.hpp"
#include "holdfast/plan/planner.hpp"

namespace holdfast::dds {

/// Where a request's scene comes from.
///  - scene_name "stool" is the file `<dir>/stool.yaml` of the first of `dirs` that has it
///    (names are [A-Za-z0-9_.-], no path separators, at most 128 characters);
///  - inline scene_yaml is parsed with relative paths (robot.urdf) resolved against
///    `inline_base_dir` (the program uses the first scene folder, so inline scenes can write
///    `robot: {urdf: ../../robots/baxter/baxter.urdf}` like the shipped examples).
struct SceneLookup {
  std::vector<std::filesystem::path> dirs;
  std::filesystem::path inline_base_dir;
};

/// A request that passed validation, with its scene loaded.
struct ResolvedRequest {
  std::string request_id;
  std::string scene_label;  ///< the scene name, or "inline" for scene_yaml
  Scene scene;
  PlannerOptions planner;
  bool verify = false;
  double state_rate_hz = 100.0;
  double force_scale = 1.0;
};

/// Validates `request` and loads its scene. Throws holdfast::InputError for every malformed
/// request, with file "PlanRequest '<id>'" (or the scene's own file/line for scene errors) and
/// the key: request_id (empty or longer than kMaxRequestIdLength), scene_name / scene_yaml
/// (neither or both given, a bad or unknown name with the folders searched), settings.strategy,
/// settings.resolution (not coarse/medium/fine/empty), settings.target_count (> 1,000,000),
/// settings.state_rate_hz (not in (0, 10000] when verifying), settings.force_scale (not finite
/// and > 0), settings.required_margin / carry_margin (given and not finite >= 1),
/// settings.max_removed_links (given and > 1,000,000), settings.time_budget_s (given and not
/// finite > 0). Scene YAML errors are parse_scene's (file "<id>.scene_yaml").
[[nodiscard]] ResolvedRequest resolve_request(const PlanRequestMessage& request,
                                              const SceneLookup& lookup);

using PlanFunction =
    std::function<PlanResult(const Scene&, const PlannerOptions&, const PlanProgressCallback&)>;
using SampleCallback = std::function<void(const ExecutionSample&)>;

struct VerifyOutcome {
  bool all_stable = false;
  std::string summary;  ///< one line, e.g. "20 operations and 7 motions stable"
};
/// Runs the dynamic check of `plan` for `request`, calling `on_sample` at request.state_rate_hz
/// of simulated time.
using VerifyFunction = std::function<VerifyOutcome(const Plan& plan, const ResolvedRequest& request,
                                                   const SampleCallback& on_sample)>;

struct ServerOptions {
  SceneLookup scenes;
  std::int64_t max_requests = 0;  ///< stop after answering this many requests; 0 = no limit
  bool verify_all = false;        ///< run the check for every request (`serve --verify`)
  /// How often run() looks at the stop flag while no request is waiting.
  std::chrono::milliseconds poll{100};
  std::ostream* log = nullptr;    ///< one line per request and outcome (null: quiet)
  /// Called with each plan right after it was published (e.g. to write plan.json); an
  /// exception from it fails the request with its message.
  std::function<void(const std::string& request_id, const Plan& plan)> on_plan;
};

/// Owns the service's endpoints on `participant`: a PlanRequest reader and Plan, PlanStatus and
/// ExecutionState writers with the default QoS of topics.hpp.
class PlanServer {
 public:
  PlanServer(Participant& participant, ServerOptions options, PlanFunction plan,
             VerifyFunction verify = {});
  ~PlanServer();
  PlanServer(const PlanServer&) = delete;
  PlanServer& operator=(const PlanServer&) = delete;

  /// Answers requests one at a time in arrival order until `stop` becomes true or
  /// max_requests have been answered. A stop while planning takes effect when the planner
  /// returns (nothing is thrown through it); a stop while verifying abandons the check at the
  /// next sample; either way that request ends PLAN_FAILED "server stopped" and its plan is not
  /// published (planning) or stays published (verifying). Returns the number of requests
  /// answered.
  std::int64_t run(const std::atomic<bool>& stop);

  /// Answers one request (run() calls this); returns the final state (kDone or kFailed).
  PlanState handle(const PlanRequestMessage& request, const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace holdfast::dds
