// Regression inputs kept from fuzzing (fuzz/, scripts/fuzz.sh): every file under
// tests/data/fuzz/stability/ must parse or be rejected with holdfast::InputError, nothing else.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "holdfast/model/input_error.hpp"
#include "holdfast/plan/stability.hpp"

namespace holdfast {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegression, StabilityInputsParseOrThrowInputError) {
  const fs::path dir = fs::path(HOLDFAST_TEST_DATA_DIR) / "fuzz" / "stability";
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());

  int rejected = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    std::ifstream in(file, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string name = file.filename().string();
    try {
      (void)parse_stability_problem(buffer.str(), name);
    } catch (const InputError& e) {
      ++rejected;
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "non-InputError exception: " << e.what();
    }
  }
  EXPECT_GE(rejected, 1);
}

// The in-memory entry point reports the same errors as the file reader, naming the given name.
TEST(FuzzRegression, ParseStabilityProblemNamesTheKey) {
  try {
    (void)parse_stability_problem(R"({"mass_kg": -1})", "mem.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mem.json"), std::string::npos) << what;
    EXPECT_NE(what.find("mass_kg"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace holdfast
