// Regression inputs of the DDS request fuzzer (fuzz/fuzz_dds_request.cpp, issue 9): every file
// under tests/data/fuzz/dds_request/ is decoded as the fuzzer decodes it and must be accepted
// or rejected with holdfast::InputError, nothing else; the expected verdicts are spelled out.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "dds_request_bytes.hpp"
#include "holdfast/dds/service.hpp"
#include "holdfast/model/input_error.hpp"

namespace {

namespace fs = std::filesystem;

TEST(DdsRequestFuzzRegression, EveryKeptInputIsAcceptedOrInputError) {
  const fs::path scenes = fs::path(HOLDFAST_SOURCE_DIR) / "examples" / "scenes";
  const holdfast::dds::SceneLookup lookup{{scenes}, scenes};
  // File -> the key its InputError names ("" = accepted).
  const std::map<std::string, std::string> expected = {
      {"path_traversal_name", "scene_name"},
      {"nan_state_rate", "settings.state_rate_hz"},
      {"huge_target_count", "settings.target_count"},
      {"nul_in_id_negative_force_scale", "settings.force_scale"},
      {"invalid_strategy", "settings.strategy"},
      {"valid_stool_coarse", ""},
      {"empty_id", "request_id"},
      {"name_and_yaml", "scene_yaml"},
      {"below_one_required_margin", "settings.required_margin"},
      {"nan_carry_margin", "settings.carry_margin"},
      {"valid_stool_margins", ""},
      {"huge_max_removed_links", "settings.max_removed_links"},
      {"negative_time_budget", "settings.time_budget_s"},
      {"valid_stool_budgets", ""},
  };
  const fs::path dir = fs::path(HOLDFAST_TEST_DATA_DIR) / "fuzz" / "dds_request";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string bytes = buffer.str();
    const auto request = holdfast::fuzz::request_from_bytes(
        reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    std::string key = "(accepted)";
    try {
      (void)holdfast::dds::resolve_request(request, lookup);
      key = "";
    } catch (const holdfast::InputError& e) {
      key = e.key();
    }  // anything else escapes and fails the test
    const std::string name = entry.path().filename().string();
    ++files;
    const auto it = expected.find(name);
    if (it != expected.end()) EXPECT_EQ(key, it->second) << name;
  }
  EXPECT_GE(files, static_cast<int>(expected.size()));
}

}  // namespace
