// The planning service (issue 7): request validation, and the serve loop of PlanServer.

#include "holdfast/dds/service.hpp"

#include <cmath>
#include <optional>
#include <ostream>
#include <sstream>
#include <system_error>
#include <utility>

#include "holdfast/dds/topics.hpp"
#include "holdfast/execute/plan_verify.hpp"  // ExecutionSample (a plain struct; nothing linked)
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/scene_loader.hpp"

namespace holdfast::dds {
namespace {

constexpr std::size_t kMaxSceneNameLength = 128;
constexpr std::uint32_t kMaxTargetCount = 1000000;
constexpr double kMaxStateRateHz = 10000.0;
constexpr std::uint32_t kMaxRemovedLinks = 1000000;

std::string quoted(const std::string& s, std::size_t max_chars = 80) {
  return "'" + s.substr(0, max_chars) + (s.size() > max_chars ? "...'" : "'");
}

std::string number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

bool valid_scene_name(const std::string& name) {
  if (name.empty() || name.size() > kMaxSceneNameLength || name == "." || name == "..") return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

std::filesystem::path find_scene(const std::string& name, const SceneLookup& lookup,
                                 const std::string& file) {
  if (!valid_scene_name(name)) {
    throw InputError(file, "scene_name",
                     quoted(name) + " is not a scene name (letters, digits, '_', '-', '.'; 1.." +
                         std::to_string(kMaxSceneNameLength) + " characters; no paths)");
  }
  std::string searched;
  for (const std::filesystem::path& dir : lookup.dirs) {
    const std::filesystem::path candidate = dir / (name + ".yaml");
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
    searched += (searched.empty() ? "" : ", ") + dir.string();
  }
  throw InputError(file, "scene_name",
                   quoted(name) + " is not a known scene (looked for " + name + ".yaml in " +
                       (searched.empty() ? std::string("no folder") : searched) + ")");
}

// Thrown from the planner's and the check's callbacks when the server is asked to stop.
struct Stopped {};

}  // namespace

ResolvedRequest resolve_request(const PlanRequestMessage& request, const SceneLookup& lookup) {
  const std::string file = "PlanRequest " + quoted(request.request_id, kMaxRequestIdLength);
  if (request.request_id.empty()) throw InputError(file, "request_id", "must not be empty");
  if (request.request_id.size() > kMaxRequestIdLength) {
    throw InputError(file, "request_id",
                     "has " + std::to_string(request.request_id.size()) + " characters, at most " +
                         std::to_string(kMaxRequestIdLength) + " are allowed");
  }
  const PlanSettingsMessage& s = request.settings;
  // Scene has no default; the settings are checked into these before it is loaded.
  struct {
    PlannerOptions planner;
    bool verify = false;
    double state_rate_hz = 0.0;
    double force_scale = 1.0;
  } out;

  // Settings first: they are cheap to check, the scene is not.
  switch (s.strategy) {
    case Strategy::kContainment: out.planner.strategy = FindStableMethod::containment; break;
    case Strategy::kNaive: out.planner.strategy = FindStableMethod::naive; break;
    default:
      throw InputError(file, "settings.strategy",
                       std::to_string(static_cast<int>(s.strategy)) +
                           " is not a strategy (0 containment, 1 naive)");
  }
  if (!s.resolution.empty()) {
    const std::optional<SamplerResolution> r = sampler_resolution_from_string(s.resolution);
    if (!r) {
      throw InputError(file, "settings.resolution",
                       quoted(s.resolution) +
                           " is not one of coarse, medium, fine (empty: the scene's own)");
    }
    out.planner.resolution = *r;
  }
  if (s.target_count > kMaxTargetCount) {
    throw InputError(file, "settings.target_count",
                     std::to_string(s.target_count) + " is more than " +
                         std::to_string(kMaxTargetCount) + " candidates");
  }
  out.planner.target_count = s.target_count;
  out.planner.seed = s.seed;
  if (!(std::isfinite(s.force_scale) && s.force_scale > 0.0)) {
    throw InputError(file, "settings.force_scale",
                     number(s.force_scale) + " must be a finite number > 0");
  }
  out.force_scale = s.force_scale;
  out.verify = s.verify;
  if (s.verify && !(std::isfinite(s.state_rate_hz) && s.state_rate_hz > 0.0 &&
                    s.state_rate_hz <= kMaxStateRateHz)) {
    throw InputError(file, "settings.state_rate_hz",
                     number(s.state_rate_hz) + " must be in (0, " + number(kMaxStateRateHz) + "] Hz");
  }
  out.state_rate_hz = s.state_rate_hz;
  // Safety factors as `holdfast plan --required-margin / --carry-margin` take them.
  const auto margin = [&](const std::optional<double>& value, const char* key) {
    if (value && !(std::isfinite(*value) && *value >= 1.0)) {
      throw InputError(file, key, number(*value) + " must be a finite number >= 1");
    }
    return value;
  };
  out.planner.required_margin = margin(s.required_margin, "settings.required_margin");
  out.planner.carry_margin = margin(s.carry_margin, "settings.carry_margin");
  // Alg. 1's give-up point and a wall-clock budget, as `holdfast plan --max-removed-links /
  // --time-budget`: a client can bound what one request costs the server.
  if (s.max_removed_links) {
    if (*s.max_removed_links > kMaxRemovedLinks) {
      throw InputError(file, "settings.max_removed_links",
                       std::to_string(*s.max_removed_links) + " is more than " +
                           std::to_string(kMaxRemovedLinks));
    }
    out.planner.max_removed_links = static_cast<int>(*s.max_removed_links);
  }
  if (s.time_budget_s) {
    if (!(std::isfinite(*s.time_budget_s) && *s.time_budget_s > 0.0)) {
      throw InputError(file, "settings.time_budget_s",
                       number(*s.time_budget_s) + " must be a finite number > 0 (s)");
    }
    out.planner.budgets.total_s = *s.time_budget_s;
  }

  const bool by_name = !request.scene_name.empty();
  const bool inline_yaml = !request.scene_yaml.empty();
  if (by_name == inline_yaml) {
    throw InputError(file, by_name ? "scene_yaml" : "scene_name",
                     by_name ? "give either scene_name or scene_yaml, not both"
                             : "give a scene: scene_name (a shipped example) or scene_yaml");
  }
  return ResolvedRequest{
      request.request_id,
      by_name ? request.scene_name : std::string("inline"),
      by_name ? load_scene(find_scene(request.scene_name, lookup, file))
              : parse_scene(request.scene_yaml, request.request_id + ".scene_yaml",
                            lookup.inline_base_dir),
      out.planner,
      out.verify,
      out.state_rate_hz,
      out.force_scale};
}

// ---- PlanServer ----

struct PlanServer::Impl {
  Impl(Participant& participant, ServerOptions o, PlanFunction p, VerifyFunction v)
      : options(std::move(o)),
        plan(std::move(p)),
        verify(std::move(v)),
        requests(participant),
        plans(participant),
        statuses(participant),
        states(participant) {}

  ServerOptions options;
  PlanFunction plan;
  VerifyFunction verify;
  Reader<PlanRequestMessage> requests;
  Writer<PlanMessage> plans;
  Writer<PlanStatusMessage> statuses;
  Writer<ExecutionStateMessage> states;
  PlanStatusMessage status;          // reused
  ExecutionStateMessage state;       // reused: the stream does not allocate per sample
  PlanMessage plan_message;

  void log(const std::string& line) const {
    if (options.log != nullptr) *options.log << "serve: " << line << std::endl;
  }

  void publish_status(const std::string& id, const std::string& stage, double progress,
                      PlanState state_value, const std::string& message) {
    status.request_id = id.size() <= kMaxRequestIdLength ? id : std::string();
    status.stage = stage;
    status.progress = progress;
    status.state = state_value;
    status.message = message;
    if (statuses.write(status) != WriteStatus::kOk) log("status of '" + id + "' not sent (timeout)");
  }
};

PlanServer::PlanServer(Participant& participant, ServerOptions options, PlanFunction plan,
                       VerifyFunction verify)
    : impl_(std::make_unique<Impl>(participant, std::move(options), std::move(plan),
                                   std::move(verify))) {
  if (!impl_->plan) throw std::invalid_argument("PlanServer: the plan function is empty");
}

PlanServer::~PlanServer() = default;

PlanState PlanServer::handle(const PlanRequestMessage& request, const std::atomic<bool>& stop) {
  Impl& m = *impl_;
  const std::string& id = request.request_id;
  m.publish_status(id, "queued", 0.0, PlanState::kQueued, "");
  const auto fail = [&](const std::string& stage, const std::string& message) {
    m.publish_status(id, stage, 1.0, PlanState::kFailed, message);
    m.log("request '" + id + "': failed: " + message);
    return PlanState::kFailed;
  };

  std::optional<ResolvedRequest> resolved_storage;
  try {
    resolved_storage.emplace(resolve_request(request, m.options.scenes));
  } catch (const InputError& e) {
    return fail("request", e.what());
  }
  const ResolvedRequest& resolved = *resolved_storage;
  m.log("request '" + id + "': scene " + resolved.scene_label);

  // Alg. 1 with progress by stage; a new status when the stage changes or moves by 5%.
  std::string stage = "sample";
  double last_reported = -1.0;
  // Never throw through plan_task: its sampler workers would be left running. A stop during
  // planning takes effect when the planner returns (progress is no longer published).
  const PlanProgressCallback progress = [&](const PlanProgress& p) {
    if (stop.load()) return;
    if (p.stage != stage || p.fraction >= last_reported + 0.05 || p.fraction >= 1.0) {
      stage = p.stage;
      last_reported = p.fraction;
      m.publish_status(id, p.stage, p.fraction, PlanState::kRunning, p.detail);
    }
  };
  m.publish_status(id, stage, 0.0, PlanState::kRunning, "");
  PlanResult result;
  try {
    result = m.plan(resolved.scene, resolved.planner, progress);
  } catch (const InputError& e) {
    return fail(stage, e.what());
  } catch (const std::exception& e) {
    return fail(stage, std::string("planner error: ") + e.what());
  }
  if (stop.load()) return fail(stage, "server stopped");
  if (!result.ok()) {
    return fail(stage, std::string(to_string(result.status)) + ": " + result.message);
  }

  m.plan_message.request_id = id;
  m.plan_message.plan = std::move(result.plan);
  const Plan& plan = m.plan_message.plan;
  if (m.plans.write(m.plan_message) != WriteStatus::kOk) return fail("publish", "writing the plan timed out");
  std::ostringstream summary;
  summary << "planned: " << plan.configurations.size() << " configurations, "
          << plan.statistics.configuration_changes << " configuration changes, "
          << plan.operations.size() << " operations";
  m.log("request '" + id + "': plan published (" + summary.str() + ")");
  if (m.options.on_plan) {
    try {
      m.options.on_plan(id, plan);
    } catch (const std::exception& e) {
      return fail("publish", e.what());
    }
  }

  if ((resolved.verify || m.options.verify_all) && m.verify) {
    m.publish_status(id, "verify", 0.0, PlanState::kRunning, "");
    std::uint64_t index = 0;
    bool streaming = true;
    m.state.request_id = id;
    // verify_plan calls this between integration steps and owns its integrator by RAII, so an
    // exception from here unwinds it cleanly: a stop abandons the check at once.
    const SampleCallback on_sample = [&](const ExecutionSample& sample) {
      if (stop.load()) throw Stopped{};
      if (!streaming) return;
      m.state.sample_index = index++;
      to_message(sample, m.state);
      // A reader stuck for max_blocking_time: stop streaming rather than stall the check.
      if (m.states.write(m.state) != WriteStatus::kOk) {
        streaming = false;
        m.log("request '" + id + "': a state reader is stuck; streaming stopped at sample " +
              std::to_string(index - 1));
      }
    };
    VerifyOutcome outcome;
    try {
      outcome = m.verify(plan, resolved, on_sample);
    } catch (const Stopped&) {
      return fail("verify", "server stopped");
    } catch (const std::exception& e) {
      return fail("verify", std::string("check error: ") + e.what());
    }
    summary << "; verify: " << (outcome.all_stable ? "stable" : "UNSTABLE") << ", " << index
            << " states";
    if (!outcome.summary.empty()) summary << ", " << outcome.summary;
    if (!outcome.all_stable) return fail("verify", summary.str());
  }
  m.publish_status(id, "done", 1.0, PlanState::kDone, summary.str());
  m.log("request '" + id + "': done: " + summary.str());
  return PlanState::kDone;
}

std::int64_t PlanServer::run(const std::atomic<bool>& stop) {
  Impl& m = *impl_;
  std::int64_t answered = 0;
  PlanRequestMessage request;
  m.log("ready");
  while (!stop.load() && (m.options.max_requests <= 0 || answered < m.options.max_requests)) {
    if (m.requests.take(request, m.options.poll) != TakeStatus::kSample) continue;
    (void)handle(request, stop);
    ++answered;
  }
  // Let readers acknowledge the last plan and status before the endpoints go away.
  (void)m.plans.wait_for_acks(std::chrono::milliseconds(2000));
  (void)m.statuses.wait_for_acks(std::chrono::milliseconds(2000));
  m.log("stopped after " + std::to_string(answered) + " requests");
  return answered;
}

}  // namespace holdfast::dds
