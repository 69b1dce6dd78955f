// Test helper: writes the synthetic stool plan (synthetic_plan.hpp) as DIR/plan.json, for the
// CTest cases that run `holdfast render` and the browser test on it.

#include <exception>
#include <filesystem>
#include <iostream>

#include "holdfast/model/robot_model.hpp"
#include "holdfast/plan/plan_io.hpp"
#include "view/synthetic_plan.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: holdfast_view_fixture DIR\n";
    return 2;
  }
  try {
    const holdfast::Scene scene = holdfast::test::stool_scene();
    const holdfast::RobotModel robot = holdfast::load_urdf_file(scene.urdf_path.string());
    std::filesystem::create_directories(argv[1]);
    holdfast::write_plan_file(holdfast::test::synthetic_plan(scene, robot),
                              std::filesystem::path(argv[1]) / "plan.json");
  } catch (const std::exception& e) {
    std::cerr << "holdfast_view_fixture: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
