// `holdfast serve [--domain N] [--loopback] [--max-requests N] [--verify] [--scenes DIR]...
//  [--plans-dir DIR]`: the planning service over DDS (issue 7, docs/dds.md). Takes PlanRequests
// one at a time in arrival order, plans (plan_task), publishes the Plan (latched), optionally
// runs the dynamic check (verify_plan) streaming ExecutionState, and reports on PlanStatus.
// Malformed requests are answered with a failed status; the server keeps serving. SIGINT /
// SIGTERM stop it cleanly (exit 0, endpoints and participant deleted; a request being planned
// is finished first, a check being run is abandoned; a second signal terminates at once).
// --plans-dir DIR also writes every published plan as DIR/<request id>.json (plan_io.hpp;
// characters outside [A-Za-z0-9_.-] become '_').
//
// Scene names are looked up as <dir>/<name>.yaml in, in order: every --scenes DIR; the installed
// examples (<prefix>/share/holdfast/examples/scenes, found from the program's own path
// <prefix>/bin/holdfast); the source tree's examples/scenes (HOLDFAST_EXAMPLE_SCENES_DIR, set
// at build time). Inline scene YAML resolves relative paths against the first of these folders
// that exists, so `robot: {urdf: ../../robots/baxter/baxter.urdf}` works as in the examples.

#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "holdfast/command.hpp"
#include "holdfast/dds/participant.hpp"
#include "holdfast/dds/service.hpp"
#include "holdfast/execute/plan_verify.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "holdfast/plan/planner.hpp"

namespace holdfast::app {
namespace {

namespace fs = std::filesystem;

// The one piece of process-wide state: a signal handler can only reach a global. A lock-free
// atomic is async-signal-safe.
std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);

// The first SIGINT/SIGTERM asks the server to stop (it finishes or abandons the current
// request, see PlanServer::run); a second one terminates at once (the default action).
extern "C" void on_stop_signal(int signal_number) {
  g_stop_requested.store(true);
  std::signal(signal_number, SIG_DFL);
}

std::vector<fs::path> scene_dirs(const std::vector<std::string>& given) {
  std::vector<fs::path> dirs(given.begin(), given.end());
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share/holdfast/examples/scenes");
  dirs.emplace_back(HOLDFAST_EXAMPLE_SCENES_DIR);
  return dirs;
}

// Robots by URDF path, loaded once and kept (immutable, shared by plan and verify).
class RobotCache {
 public:
  const RobotModel& get(const fs::path& urdf) {
    auto it = robots_.find(urdf.string());
    if (it == robots_.end()) {
      it = robots_.emplace(urdf.string(), std::make_unique<RobotModel>(load_urdf_file(urdf.string())))
               .first;
    }
    return *it->second;
  }

 private:
  std::map<std::string, std::unique_ptr<RobotModel>> robots_;
};

struct ServeOptions {
  std::uint32_t domain = 0;
  bool loopback = false;
  std::int64_t max_requests = 0;
  bool verify = false;
  std::vector<std::string> scenes;
  std::string plans_dir;
};

// A request id as a file name: characters other than [A-Za-z0-9_.-] become '_'.
std::string file_stem(const std::string& id) {
  std::string out = id;
  for (char& c : out) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) c = '_';
  }
  return out == "." || out == ".." ? "_" : out;
}

int run_serve(const ServeOptions& o) {
  if (o.domain > 230) {
    throw InputError("(command line)", "--domain", std::to_string(o.domain) + " is not a domain id (0..230)");
  }
  if (o.max_requests < 0) {
    throw InputError("(command line)", "--max-requests",
                     std::to_string(o.max_requests) + " must be >= 0 (0: no limit)");
  }
  dds::ServerOptions options;
  options.scenes.dirs = scene_dirs(o.scenes);
  for (const fs::path& dir : options.scenes.dirs) {
    std::error_code ec;
    if (fs::is_directory(dir, ec)) {
      options.scenes.inline_base_dir = dir;
      break;
    }
  }
  options.max_requests = o.max_requests;
  options.verify_all = o.verify;
  options.log = &std::cout;
  if (!o.plans_dir.empty()) {
    const fs::path dir = o.plans_dir;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      throw InputError("(command line)", "--plans-dir", "'" + o.plans_dir + "' is not a folder");
    }
    options.on_plan = [dir](const std::string& id, const Plan& plan) {
      write_plan_file(plan, dir / (file_stem(id) + ".json"));
    };
  }

  auto robots = std::make_shared<RobotCache>();
  const dds::PlanFunction plan = [robots](const Scene& scene, const PlannerOptions& planner,
                                          const PlanProgressCallback& progress) {
    return plan_task(scene, robots->get(scene.urdf_path), planner, progress);
  };
  const dds::VerifyFunction verify = [robots](const Plan& p, const dds::ResolvedRequest& request,
                                              const dds::SampleCallback& on_sample) {
    PlanVerifySettings settings;
    settings.force_scale = request.force_scale;
    settings.state_rate_hz = request.state_rate_hz;
    const PlanVerifyReport report =
        verify_plan(p, request.scene, robots->get(request.scene.urdf_path), settings, on_sample);
    int bad_ops = 0, bad_motions = 0;
    for (const OperationVerdict& v : report.operations) bad_ops += !v.stable;
    for (const MotionVerdict& v : report.motions) bad_motions += !v.stable;
    std::ostringstream summary;
    summary << report.operations.size() << " operations (" << bad_ops << " unstable), "
            << report.motions.size() << " motion steps (" << bad_motions << " unstable), "
            << report.simulated_s << " s simulated";
    return dds::VerifyOutcome{report.all_stable(), summary.str()};
  };

  dds::ParticipantSettings settings;
  settings.domain_id = o.domain;
  settings.loopback_only = o.loopback;
  {
    dds::Participant participant(settings);
    dds::PlanServer server(participant, options, plan, verify);
    g_stop_requested.store(false);
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    (void)server.run(g_stop_requested);
  }  // endpoints, then the participant, deleted here
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return kOk;
}

}  // namespace

Command register_serve(CLI::App& app) {
  auto opt = std::make_shared<ServeOptions>();
  CLI::App* sub = app.add_subcommand(
      "serve",
      "Answer planning requests over DDS (topics holdfast_plan_request -> holdfast_plan_status, "
      "holdfast_plan, holdfast_execution_state); see docs/dds.md");
  sub->add_option("--domain", opt->domain, "DDS domain id (0..230)")->capture_default_str();
  sub->add_flag("--loopback", opt->loopback,
                "Use the shipped loopback-only DDS configuration instead of CYCLONEDDS_URI");
  sub->add_option("--max-requests", opt->max_requests,
                  "Stop after answering N requests (0: serve until SIGINT/SIGTERM)")
      ->capture_default_str();
  sub->add_flag("--verify", opt->verify,
                "Run the dynamic check (and stream ExecutionState) for every request, not only "
                "those that ask for it");
  sub->add_option("--scenes", opt->scenes,
                  "Folder of scenes that requests may name (searched first; repeatable)");
  sub->add_option("--plans-dir", opt->plans_dir,
                  "Also write each published plan as plan.json to DIR/<request id>.json");
  return {sub, [opt]() -> int { return run_serve(*opt); }};
}

}  // namespace holdfast::app
