// render_plan: every picture of a plan, written atomically into one folder.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "holdfast/model/input_error.hpp"
#include "holdfast/model/output_file.hpp"
#include "holdfast/plan/plan_check.hpp"
#include "holdfast/view/render.hpp"
#include "view_detail.hpp"

namespace holdfast {

RenderResult render_plan(const Plan& plan, const Scene& scene, const RobotModel& robot,
                         const RenderOptions& options) {
  if (const std::optional<std::string> mismatch = task_mismatch(plan, scene)) {
    throw std::invalid_argument("render: " + *mismatch);
  }
  std::error_code ec;
  if (!std::filesystem::is_directory(options.output_dir, ec)) {
    throw InputError(options.output_dir.string(), "-o", "output folder does not exist");
  }
  RenderResult result;
  const auto write = [&](const std::string& name, const std::string& text, const std::string& what) {
    const std::filesystem::path path = options.output_dir / name;
    write_file_atomically(path, text);
    result.files.push_back({path, what, text.size()});
  };
  if (options.write_svgs) {
    for (std::size_t k = 1; k < plan.configurations.size(); ++k) {
      const PlanSegment* segment = detail::segment_of(plan, static_cast<int>(k));
      std::string what = "configuration " + std::to_string(k);
      if (segment) {
        what += " (operations " + std::to_string(segment->first_operation + 1) + "-" +
                std::to_string(segment->last_operation + 1) + ")";
      }
      write("configuration_" + std::to_string(k) + ".svg",
            configuration_svg(plan, scene, static_cast<int>(k), options), what);
    }
    write("margins.svg", margins_svg(plan, options.verification),
          options.verification ? "margins and simulated drift per operation" : "margins per operation");
  }
  if (options.write_viewer) {
    if (viewer_available()) {
      write("viewer.html", viewer_html(plan, scene, robot, options), "3-D viewer (open in a browser)");
    } else {
      result.notes.push_back(
          "viewer.html skipped: this holdfast was built without the viewer bundle "
          "(HOLDFAST_BUILD_VIEWER=OFF or node/npm missing at build time)");
    }
  }
  return result;
}

}  // namespace holdfast
