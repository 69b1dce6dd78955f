// libFuzzer target: URDF XML bytes -> holdfast::load_urdf_string.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "holdfast/model/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return holdfast::fuzz::run_parser([&] { (void)holdfast::load_urdf_string(text, "fuzz.urdf"); });
}
