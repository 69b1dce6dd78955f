// libFuzzer target: a DDS PlanRequest payload (dds_request_bytes.hpp) -> the server's request
// validation and scene loading (holdfast::dds::resolve_request). Scene names resolve against
// examples/scenes, so valid names reach the scene loader and the settings checks; inline YAML
// reaches parse_scene. Bad requests must be InputError, nothing else (fuzz_common.hpp).
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "dds_request_bytes.hpp"
#include "fuzz_common.hpp"
#include "holdfast/dds/service.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir =
      std::filesystem::path(HOLDFAST_SOURCE_DIR) / "examples" / "scenes";
  static const holdfast::dds::SceneLookup lookup{{dir}, dir};
  const holdfast::dds::PlanRequestMessage request = holdfast::fuzz::request_from_bytes(data, size);
  return holdfast::fuzz::run_parser([&] { (void)holdfast::dds::resolve_request(request, lookup); });
}
