// Candidate sampling (Alg. 1 line 1) on the four example scenes at the three resolutions:
// candidates kept per second of wall time (2 threads), the share of the workers' time spent in
// each stage (geometry incl. the setup before the first family, IK, collision, torque, access),
// the counts, and a checksum of the kept set in the label ("set ..."): a speed-up that must not
// change the set shows the same checksum before and after. One run per case; speed targets are
// reported here, never asserted in tests.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/sampler.hpp"

namespace {

using namespace holdfast;

// FNV-1a over the kept set (poses, joints, openings, robot sites, access bits): equal sets give
// equal checksums, so a speed-up that must not change the set can be checked from the output.
std::uint64_t checksum(const SampledCandidates& out) {
  std::uint64_t h = 1469598103934665603ULL;
  auto bytes = [&h](const void* data, std::size_t n) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  };
  for (std::size_t i = 0; i < out.candidates.size(); ++i) {
    const Candidate& c = out.candidates[i];
    bytes(c.T_world_object.matrix().data(), sizeof(double) * 16);
    bytes(c.q_left.data(), sizeof(double) * 7);
    bytes(c.q_right.data(), sizeof(double) * 7);
    bytes(&c.gripper_left_m, sizeof(double));
    bytes(&c.gripper_right_m, sizeof(double));
    for (const RobotContact& rc : c.profile.robot) {
      const int v[3] = {static_cast<int>(rc.arm), static_cast<int>(rc.kind), rc.site};
      bytes(v, sizeof(v));
    }
    const AccessMask& m = out.access[i];
    for (std::size_t k = 0; k < m.size(); ++k) {
      const char bit = m.test(k) ? 1 : 0;
      bytes(&bit, 1);
    }
  }
  return h;
}

const char* const kScenes[] = {"rectangle_cut", "stool", "chair_assembly", "wave_cut"};
const SamplerResolution kResolutions[] = {SamplerResolution::coarse, SamplerResolution::medium,
                                          SamplerResolution::fine};

void BM_Sample(benchmark::State& state) {
  const std::string name = kScenes[state.range(0)];
  const Scene scene = load_scene(std::string(HOLDFAST_SOURCE_DIR) + "/examples/scenes/" + name + ".yaml");
  const RobotModel robot = load_urdf_file(scene.urdf_path.string());
  CandidateSamplerSettings settings;
  settings.resolution = kResolutions[state.range(1)];
  settings.threads = static_cast<int>(state.range(2));
  settings.seed = 1;
  const SamplerInputs inputs{scene.object, scene.environment, scene.task, &robot};
  SamplerCounts counts;
  std::uint64_t sum = 0;
  for (auto _ : state) {
    const SampledCandidates out = sample_candidates(inputs, settings);
    counts = out.counts;
    sum = checksum(out);
    benchmark::DoNotOptimize(out.candidates.data());
  }
  const double worker_s = counts.geometry_s + counts.ik_s + counts.collision_s + counts.torque_s + counts.access_s;
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(sum));
  state.SetLabel(name + "/" + std::string(to_string(settings.resolution)) + " set " + hex);
  state.counters["kept"] = static_cast<double>(counts.kept);
  state.counters["evaluated"] = static_cast<double>(counts.evaluated);
  state.counters["cand_per_s"] = counts.kept / counts.wall_s;
  state.counters["wall_s"] = counts.wall_s;
  state.counters["ik_share"] = counts.ik_s / worker_s;
  state.counters["collision_share"] = counts.collision_s / worker_s;
  state.counters["torque_share"] = counts.torque_s / worker_s;
  state.counters["geometry_share"] = counts.geometry_s / worker_s;
  state.counters["access_share"] = counts.access_s / worker_s;
  state.counters["worker_s"] = worker_s;
  state.counters["setup_s"] = counts.setup_s;
  state.counters["out_of_reach"] = static_cast<double>(counts.out_of_reach);
  // Share of the threads' wall time spent in timed stages (the rest: setup, idle, waiting).
  state.counters["busy_share"] = worker_s / (settings.threads * counts.wall_s);
  state.counters["ik_failures"] = static_cast<double>(counts.ik_failures);
  state.counters["collisions"] = static_cast<double>(counts.collisions);
  state.counters["torque_rej"] = static_cast<double>(counts.torque_rejections);
}

BENCHMARK(BM_Sample)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1, 2}, {2}})
    ->ArgNames({"scene", "resolution", "threads"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
