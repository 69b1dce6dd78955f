// `holdfast sample SCENE.yaml [--resolution coarse|medium|fine | --target N] [--seed S]
//  [--threads T] -o candidates.json`: samples the candidate configurations Q_s (Alg. 1 line 1)
// and writes them in the format of docs/candidates-format.md; prints the counts to stdout and
// progress to stderr. Bad input throws holdfast::InputError (exit code 2).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "holdfast/command.hpp"
#include "holdfast/model/input_error.hpp"
#include "holdfast/model/output_file.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"
#include "holdfast/plan/sampler.hpp"

namespace holdfast::app {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json pose_json(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"xyz_m", vec(T.translation())}, {"quat_wxyz", json::array({q.w(), q.x(), q.y(), q.z()})}};
}

json arm_json(const Eigen::Matrix<double, 7, 1>& q) {
  json a = json::array();
  for (int i = 0; i < 7; ++i) a.push_back(q[i]);
  return a;
}

std::string access_bits(const AccessMask& mask) {
  std::string s;
  for (std::size_t k = 0; k < mask.size(); ++k) s.push_back(mask.test(k) ? '1' : '0');
  return s;
}

json counts_json(const SamplerCounts& c) {
  return {{"regions", c.regions},
          {"placements", c.placements},
          {"rejected_placements", c.rejected_placements},
          {"grasp_sites", c.grasp_sites},
          {"press_sites", c.press_sites},
          {"robot_contact_choices", c.robot_contact_choices},
          {"evaluated", c.evaluated},
          {"unsupported", c.unsupported},
          {"pad_in_support", c.pad_in_support},
          {"out_of_reach", c.out_of_reach},
          {"ik_failures", c.ik_failures},
          {"collisions", c.collisions},
          {"torque_rejections", c.torque_rejections},
          {"skipped_robot_free", c.skipped_robot_free},
          {"kept", c.kept},
          {"robot_checked", c.robot_checked},
          {"seconds", {{"wall", c.wall_s}, {"geometry", c.geometry_s}, {"ik", c.ik_s},
                       {"collision", c.collision_s}, {"torque", c.torque_s}, {"access", c.access_s}}}};
}

json candidates_json(const Scene& scene, const SampledCandidates& out) {
  json doc;
  doc["format"] = "holdfast-candidates";
  doc["version"] = 1;
  doc["scene"] = scene.source_file.string();
  doc["operations"] = scene.task.operations.size();
  const CandidateSamplerSettings& s = out.settings;
  doc["settings"] = {{"resolution", std::string(to_string(s.resolution))},
                     {"target_count", out.steps.target_count},
                     {"seed", s.seed},
                     {"position_step_m", out.steps.position_step_m},
                     {"yaw_steps", out.steps.yaw_steps},
                     {"site_step_m", out.steps.site_step_m},
                     {"grip_force_limit_N", s.gripper.grip_force_limit_N},
                     {"press_force_limit_N", s.gripper.press_force_limit_N},
                     {"pad_mu", s.gripper.pad_mu},
                     {"friction_edges", s.friction_edges}};
  doc["counts"] = counts_json(out.counts);
  json grasp = json::array();
  for (const GraspSite& g : out.sites.grasp) {
    grasp.push_back({{"box", g.box_index}, {"face_a", g.face_a}, {"face_b", g.face_b},
                     {"pad_a_object_m", vec(g.pad_a_object_m)}, {"pad_b_object_m", vec(g.pad_b_object_m)},
                     {"approach_object", vec(g.approach_object)}, {"opening_m", g.opening_m},
                     {"T_object_gripper", pose_json(g.T_object_gripper)}});
  }
  json press = json::array();
  for (const PressSite& p : out.sites.press) {
    press.push_back({{"face", p.face}, {"uv_m", json::array({p.uv_m.x(), p.uv_m.y()})},
                     {"point_object_m", vec(p.point_object_m)},
                     {"T_object_gripper", pose_json(p.T_object_gripper)}});
  }
  doc["sites"] = {{"grasp", grasp}, {"press", press}};
  json list = json::array();
  for (std::size_t i = 0; i < out.candidates.size(); ++i) {
    const Candidate& c = out.candidates[i];
    json env = json::array();
    for (const EnvironmentContact& e : c.profile.environment) {
      json region = json::array();
      for (const Eigen::Vector2d& v : e.region_face_m) region.push_back(json::array({v.x(), v.y()}));
      env.push_back({{"support_face", e.support_face}, {"object_face", e.object_face},
                     {"region_face_m", region}, {"mu", e.mu}, {"material", e.material}});
    }
    json robot = json::array();
    for (const RobotContact& r : c.profile.robot) {
      json points = json::array();
      for (const PointContact& p : r.points_object) {
        json point = {{"position_m", vec(p.position_m)}, {"normal", vec(p.normal)}};
        if (p.limit_group >= 0) point["limit_group"] = p.limit_group;
        points.push_back(point);
      }
      robot.push_back({{"arm", to_string(r.arm)}, {"kind", to_string(r.kind)}, {"site", r.site},
                       {"max_normal_force_N", r.max_normal_force_N}, {"mu", r.mu},
                       {"points_object", points}});
    }
    list.push_back({{"T_world_object", pose_json(c.T_world_object)},
                    {"q_left", arm_json(c.q_left)},
                    {"q_right", arm_json(c.q_right)},
                    {"gripper_left_m", c.gripper_left_m},
                    {"gripper_right_m", c.gripper_right_m},
                    {"gravity_dir_object", vec(c.profile.gravity_dir_object)},
                    {"environment", env},
                    {"robot", robot},
                    {"access", access_bits(out.access[i])}});
  }
  doc["candidates"] = list;
  return doc;
}

void print_counts(const SampledCandidates& out, std::ostream& os) {
  const SamplerCounts& c = out.counts;
  os << "regions: " << c.regions << "\n"
     << "placements: " << c.placements << " (" << c.rejected_placements << " rejected)\n"
     << "sites: " << c.grasp_sites << " grasp, " << c.press_sites << " press\n"
     << "robot contact choices: " << c.robot_contact_choices << " (" << c.pad_in_support
     << " site placements with a pad or fingertip inside a support)\n"
     << "evaluated: " << c.evaluated << "\n"
     << "unsupported under gravity: " << c.unsupported << "\n";
  if (c.robot_checked) {
    os << "out of reach: " << c.out_of_reach << "\n"
       << "IK failures: " << c.ik_failures << "\n"
       << "collisions: " << c.collisions << "\n"
       << "torque rejections: " << c.torque_rejections << "\n";
  } else {
    os << "kinematic filter: off (no robot)\n";
  }
  os << "skipped (no robot contact, share cap): " << c.skipped_robot_free << "\n";
  os << "kept: " << c.kept << " (target " << out.steps.target_count << ")\n";
  char line[160];
  std::snprintf(line, sizeof(line), "time: %.2f s wall; ik %.2f s, collision %.2f s, torque %.2f s, access %.2f s (summed over threads)\n",
                c.wall_s, c.ik_s, c.collision_s, c.torque_s, c.access_s);
  os << line;
}

}  // namespace

Command register_sample(CLI::App& app) {
  struct Options {
    std::string scene;
    std::string resolution;
    std::size_t target = 0;
    std::optional<std::uint64_t> seed;
    int threads = 2;
    std::string output;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("sample", "Sample the candidate configurations Q_s of a scene "
                                               "(Alg. 1 line 1) and write them as JSON");
  sub->add_option("scene", opt->scene, "Scene file (YAML)")->required();
  auto* res = sub->add_option("--resolution", opt->resolution,
                              "coarse | medium | fine (about 144, 560, 1172 candidates); default: the scene's setting");
  auto* tgt = sub->add_option("--target", opt->target, "Keep N candidates instead (scaling studies)");
  res->excludes(tgt);
  tgt->excludes(res);
  sub->add_option("--seed", opt->seed, "Seed (default: the scene's setting)");
  sub->add_option("--threads", opt->threads, "Worker threads (the result does not depend on it)");
  sub->add_option("-o,--output", opt->output, "Output JSON file")->required();
  sub->add_flag("-q,--quiet", opt->quiet, "No progress on stderr");

  return {sub, [opt]() -> int {
            const Scene scene = load_scene(opt->scene);
            const std::filesystem::path out_folder = std::filesystem::path(opt->output).parent_path();
            if (!out_folder.empty() && !std::filesystem::is_directory(out_folder)) {
              throw InputError(opt->output, "-o", "the folder '" + out_folder.string() + "' does not exist");
            }
            CandidateSamplerSettings settings;
            settings.resolution = scene.settings.sampler.resolution;
            settings.seed = scene.settings.sampler.seed;
            settings.friction_edges = scene.settings.stability.friction_edges;
            if (!opt->resolution.empty()) {
              const auto r = sampler_resolution_from_string(opt->resolution);
              if (!r) {
                throw InputError("", "--resolution",
                                 "'" + opt->resolution + "' is not a resolution (expected coarse, medium or fine)");
              }
              settings.resolution = *r;
            }
            if (opt->target > 0) settings.target_count = opt->target;
            if (opt->seed) settings.seed = *opt->seed;
            if (opt->threads < 1) {
              throw InputError("", "--threads", std::to_string(opt->threads) + " is not a thread count (expected >= 1)");
            }
            settings.threads = opt->threads;

            const RobotModel robot = load_urdf_file(scene.urdf_path.string());
            const SamplerInputs inputs{scene.object, scene.environment, scene.task, &robot};
            SamplerProgressCallback progress;
            if (!opt->quiet) {
              // At most one line a second (a long run would flood a log otherwise).
              auto last = std::make_shared<std::chrono::steady_clock::time_point>();
              progress = [last](const SamplerProgress& p) {
                const auto now = std::chrono::steady_clock::now();
                if (now - *last < std::chrono::seconds(1)) return;
                *last = now;
                std::fprintf(stderr, "sample: %zu of %zu evaluated, %zu of %zu kept\n", p.evaluated,
                             p.pool, p.kept, p.target);
              };
            }
            const SampledCandidates out = sample_candidates(inputs, settings, progress);
            // Written whole or not at all: a failed run never truncates an existing file.
            write_file_atomically(opt->output, candidates_json(scene, out).dump(1) + "\n");
            print_counts(out, std::cout);
            return out.candidates.empty() ? kFailed : kOk;
          }};
}

}  // namespace holdfast::app
