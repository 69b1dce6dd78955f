// libFuzzer target: scene YAML bytes -> holdfast::parse_scene. Relative robot paths resolve
// against examples/scenes so the seed scenes reach the deeper checks.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "fuzz_common.hpp"
#include "holdfast/model/scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::filesystem::path base_dir =
      std::filesystem::path(HOLDFAST_SOURCE_DIR) / "examples" / "scenes";
  return holdfast::fuzz::run_parser(
      [&] { (void)holdfast::parse_scene(text, "fuzz.yaml", base_dir); });
}
