// libFuzzer target: stability problem JSON bytes -> holdfast::parse_stability_problem.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "holdfast/plan/stability.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return holdfast::fuzz::run_parser(
      [&] { (void)holdfast::parse_stability_problem(text, "fuzz.json"); });
}
