#pragma once
// Pictures of a plan (issue 8): one SVG per planned configuration, an SVG plot of the margins
// (and of the simulated drift when a verification report is given), and viewer.html, one
// self-contained page showing the plan in 3-D (docs/viewer.md).
//
// Typical use (what `holdfast render` and `holdfast plan` do):
//   const Plan plan = read_plan_file("out/plan.json");
//   const Scene scene = load_scene(plan.scene_file);
//   const RobotModel robot = load_urdf_file(scene.urdf_path.string());
//   RenderOptions options;
//   options.output_dir = "out";
//   for (const RenderedFile& f : render_plan(plan, scene, robot, options)) std::cout << f.path;
//
// Frames: pictures are drawn in the world frame (top view: x to the right, y up; side view: x to
// the right, z up). Everything a plan holds in the object frame is placed with the
// configuration's T_world_object.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene.hpp"
#include "holdfast/plan/plan.hpp"

namespace holdfast {

/// One operation of verify's JSON report (`holdfast verify PLAN --json FILE`).
struct VerifiedOperation {
  int configuration = 0;
  int operation = 0;
  std::string label;
  double planned_margin = 0.0;
  double drift_m = 0.0;
  double rotation_rad = 0.0;
  bool stable = false;
};

/// The part of verify's report the pictures use.
struct VerificationReport {
  std::string plan_file;
  double force_scale = 1.0;
  bool all_stable = false;
  std::vector<VerifiedOperation> operations;
};

/// Parses verify's JSON report; throws InputError naming `file_name_for_messages`, the key
/// (e.g. "operations[3].drift_m") and the value for malformed input.
[[nodiscard]] VerificationReport parse_verification(const std::string& json_text,
                                                    const std::string& file_name_for_messages);
/// Reads and parses the report at `path` (InputError when it cannot be read).
[[nodiscard]] VerificationReport read_verification_file(const std::filesystem::path& path);

struct RenderOptions {
  std::filesystem::path output_dir;  ///< must exist (InputError otherwise)
  std::optional<VerificationReport> verification;
  bool write_svgs = true;
  /// viewer.html needs the JavaScript bundle built in (viewer_available()); without it the page
  /// is skipped and a note says why.
  bool write_viewer = true;
  /// Each trajectory step keeps at most this many waypoints in viewer.html (first and last always
  /// kept), so the page stays small; >= 2.
  int max_points_per_step = 24;
  double svg_view_width_px = 560.0;  ///< width of each of the two views of a configuration
  double svg_view_height_px = 420.0;
};

struct RenderedFile {
  std::filesystem::path path;
  std::string what;  ///< e.g. "configuration 2 (operations 6-10)", "margins", "3-D viewer"
  std::size_t bytes = 0;
};

struct RenderResult {
  std::vector<RenderedFile> files;
  std::vector<std::string> notes;  ///< e.g. "viewer.html skipped: ..."
};

/// Writes configuration_<k>.svg for k = 1..K, margins.svg and viewer.html into
/// options.output_dir, each atomically (write_file_atomically). `robot` is the scene's URDF
/// (needed for the robot in viewer.html). Throws InputError when the folder is missing or not
/// writable, std::invalid_argument when the plan does not fit the scene (its operations not the
/// scene's task, plan_check.hpp task_mismatch, before anything is written; an environment
/// contact naming an object face the scene's object does not have, more arms than the robot has).
[[nodiscard]] RenderResult render_plan(const Plan& plan, const Scene& scene,
                                       const RobotModel& robot, const RenderOptions& options);

// ---- the pieces, exposed for tests ----

/// configuration_<k>.svg of plan.configurations[k] (k >= 1; k = 0, q0, is drawn too): top and
/// side views of the environment and the object; every element carries a class:
///   hf-structure / hf-object   boxes (a polygon each)
///   hf-env-contact             one polygon per environmental contact region
///   hf-robot-contact           one group per robot contact (its points as circles, arm colour)
///   hf-operation               one group per operation the configuration covers: marker (drill
///                              point, cut segment), force arrow, margin label (hf-margin-label)
/// and data-view="top" | "side". Throws std::out_of_range for k outside the plan.
[[nodiscard]] std::string configuration_svg(const Plan& plan, const Scene& scene, int k,
                                            const RenderOptions& options = {});

/// margins.svg: the margin of every operation (one hf-margin-point circle each, joined by
/// hf-margin-line polylines coloured by configuration); with a report, a second panel with one
/// hf-drift-bar per verified operation.
[[nodiscard]] std::string margins_svg(const Plan& plan,
                                      const std::optional<VerificationReport>& verification);

/// The plan's data as embedded in viewer.html (JSON text; docs/viewer.md): link poses by
/// forward kinematics per configuration and per (sub-sampled) waypoint.
[[nodiscard]] std::string viewer_data_json(const Plan& plan, const Scene& scene,
                                           const RobotModel& robot, const RenderOptions& options);

/// True when this build carries the viewer's JavaScript bundle (HOLDFAST_BUILD_VIEWER).
[[nodiscard]] bool viewer_available();

/// viewer.html: the bundled page with the data inlined. Throws std::logic_error when
/// !viewer_available().
[[nodiscard]] std::string viewer_html(const Plan& plan, const Scene& scene,
                                      const RobotModel& robot, const RenderOptions& options);

/// Which configuration covers each operation (-1 for none): from plan.segments.
[[nodiscard]] std::vector<int> operation_configurations(const Plan& plan);
/// The margin of each operation from plan.segments (NaN where none is given).
[[nodiscard]] std::vector<double> operation_margins(const Plan& plan);

}  // namespace holdfast
