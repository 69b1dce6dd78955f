// Regression inputs kept from fuzzing (fuzz/, scripts/fuzz.sh): every file under
// tests/data/fuzz/{scene,urdf}/ must parse or be rejected with holdfast::InputError, nothing else.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "holdfast/model/input_error.hpp"
#include "holdfast/model/robot_model.hpp"
#include "holdfast/model/scene_loader.hpp"

namespace holdfast {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const std::string& parser) {
  const fs::path dir = fs::path(HOLDFAST_TEST_DATA_DIR) / "fuzz" / parser;
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Runs `parse` on every regression file; returns how many were rejected with InputError.
template <class Parse>
int expect_success_or_input_error(const std::vector<fs::path>& files, Parse parse) {
  int rejected = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::string text = read_all(file);
    const std::string name = file.filename().string();
    try {
      parse(text, name);
    } catch (const InputError& e) {
      ++rejected;
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "non-InputError exception: " << e.what();
    }
  }
  return rejected;
}

TEST(FuzzRegression, SceneInputsParseOrThrowInputError) {
  const auto files = files_in("scene");
  ASSERT_FALSE(files.empty());
  const fs::path base_dir = fs::path(HOLDFAST_SOURCE_DIR) / "examples" / "scenes";
  const int rejected = expect_success_or_input_error(
      files, [&](const std::string& text, const std::string& name) {
        (void)parse_scene(text, name, base_dir);
      });
  EXPECT_GE(rejected, 1);
}

TEST(FuzzRegression, UrdfInputsLoadOrThrowInputError) {
  const auto files = files_in("urdf");
  ASSERT_FALSE(files.empty());
  const int rejected = expect_success_or_input_error(
      files, [](const std::string& text, const std::string& name) {
        (void)load_urdf_string(text, name);
      });
  EXPECT_GE(rejected, 1);
}

// TinyXML recursion: 100k nested elements overflowed the stack inside urdf::parseURDF; now the
// nesting check rejects the file first, naming the limit and the line of the offending tag.
TEST(FuzzRegression, DeeplyNestedUrdfIsRejectedBeforeUrdfdom) {
  std::string xml = "<robot name=\"r\">\n";
  for (int i = 0; i < 300; ++i) xml += "<a x='>'>";
  try {
    (void)load_urdf_string(xml, "deep.urdf");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("deep.urdf:2: robot: XML elements nest deeper than 256 levels"),
              std::string::npos)
        << what;
  }
  // Comments, self-closing tags and end tags do not count towards the depth.
  std::string flat = "<robot name=\"r\">";
  for (int i = 0; i < 1000; ++i) flat += "<!-- <x> --><a/><b></b>";
  flat += "<link name=\"base\"/></robot>";
  try {
    (void)load_urdf_string(flat, "flat.urdf");
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("nest deeper"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace holdfast
