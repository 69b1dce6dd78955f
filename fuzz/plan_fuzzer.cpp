// libFuzzer target: plan.json bytes -> holdfast::parse_plan (docs/plan-format.md). InputError is
// the expected answer to bad input; any other exception, a crash or a sanitizer report is a
// finding. Seeds: tests/data/plan, tests/data/fuzz/plan (scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "holdfast/plan/plan_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return holdfast::fuzz::run_parser([&] { (void)holdfast::parse_plan(text, "fuzz.json"); });
}
