// `holdfast check-stability PROBLEM.json`: the stability check of Eq. 2 on one problem file
// (schema: docs/stability-problem.md). Prints one JSON object:
//   {"stable": bool, "status": "stable"|"unstable"|"numerical_failure",
//    "margin": number, "margin_status": "finite"|"unbounded"|"none",
//    "forces": [[fx, fy, fz], ...], "friction_edges": k}
// margin: +infinity is printed as 1e300 ("unbounded"); "none" (printed 0) means no scale s >= 0
// of the operation wrench is resisted. forces: the min-norm distribution (Eq. 2a) in the file's
// frame, one per contact in file order; [] when not stable.
// Exit code: 0 stable, 1 unstable, 2 bad file, 3 numerical failure.

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "holdfast/command.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast::app {

Command register_check_stability(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "check-stability",
      "Check whether contacts hold an object against gravity and one operation wrench (Eq. 2); "
      "print the verdict, margin and min-norm contact forces as JSON.");
  auto path = std::make_shared<std::string>();
  sub->add_option("PROBLEM", *path, "the problem file (JSON, see docs/stability-problem.md)")
      ->required();
  return {sub, [path]() {
            const StabilityProblemFile file = read_stability_problem(*path);
            const StabilityResult r =
                check_stability(file.problem, file.settings, StabilityQuery{true, true});
            nlohmann::ordered_json out;
            out["stable"] = r.stable();
            out["status"] = to_string(r.status);
            double margin = r.margin;
            std::string margin_status = "finite";
            if (std::isnan(margin)) {
              margin = 0.0;
              margin_status = "failed";
            } else if (std::isinf(margin) && margin > 0) {
              margin = 1e300;
              margin_status = "unbounded";
            } else if (std::isinf(margin)) {
              margin = 0.0;
              margin_status = "none";
            }
            out["margin"] = margin;
            out["margin_status"] = margin_status;
            out["forces"] = nlohmann::ordered_json::array();
            for (const Eigen::Vector3d& f : r.forces)
              out["forces"].push_back({f.x(), f.y(), f.z()});
            out["friction_edges"] = file.settings.friction_edges;
            std::cout << out.dump() << "\n";
            switch (r.status) {
              case StabilityStatus::stable: return static_cast<int>(kOk);
              case StabilityStatus::unstable: return static_cast<int>(kFailed);
              case StabilityStatus::numerical_failure: break;
            }
            return static_cast<int>(kInternal);
          }};
}

}  // namespace holdfast::app
