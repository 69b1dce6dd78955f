#include "holdfast/model/output_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "holdfast/model/input_error.hpp"

namespace holdfast {
namespace {

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class OutputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("holdfast_output_file_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  std::filesystem::path folder_;
};

TEST_F(OutputFileTest, WritesTheWholeTextAndLeavesNoTemporaryFile) {
  const std::filesystem::path path = folder_ / "plan.json";
  write_file_atomically(path, "{\"a\": 1}\n");
  EXPECT_EQ(read_all(path), "{\"a\": 1}\n");
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder_)) {
    (void)entry;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  struct stat info {};
  ASSERT_EQ(::stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);
}

TEST_F(OutputFileTest, ReplacesAnExistingFile) {
  const std::filesystem::path path = folder_ / "out.txt";
  write_file_atomically(path, "old");
  write_file_atomically(path, "new contents");
  EXPECT_EQ(read_all(path), "new contents");
}

TEST_F(OutputFileTest, MissingFolderIsBadInputNamingThePath) {
  const std::filesystem::path path = folder_ / "no_such_folder" / "out.txt";
  try {
    write_file_atomically(path, "text");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(std::string(e.what()).find("cannot write"), std::string::npos) << e.what();
  }
}

TEST_F(OutputFileTest, AFailedWriteKeepsThePreviousFile) {
  const std::filesystem::path path = folder_ / "keep.txt";
  write_file_atomically(path, "previous");
  // A target that is a folder cannot be replaced by rename: the write fails as a whole.
  const std::filesystem::path folder_target = folder_ / "a_folder";
  std::filesystem::create_directories(folder_target / "inside");
  EXPECT_THROW(write_file_atomically(folder_target, "text"), InputError);
  EXPECT_TRUE(std::filesystem::is_directory(folder_target / "inside"));
  EXPECT_EQ(read_all(path), "previous");
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder_)) {
    (void)entry;
    ++entries;
  }
  EXPECT_EQ(entries, 2);  // keep.txt and a_folder: no temporary left behind
}

}  // namespace
}  // namespace holdfast
