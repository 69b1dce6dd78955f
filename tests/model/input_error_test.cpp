#include "holdfast/model/input_error.hpp"

#include <gtest/gtest.h>

namespace holdfast {
namespace {

TEST(InputError, NamesFileLineKeyAndMessage) {
  const InputError error("scene.yaml", "object.mass_kg", "must be positive, got -1", 12);
  EXPECT_STREQ(error.what(), "scene.yaml:12: object.mass_kg: must be positive, got -1");
  EXPECT_EQ(error.file(), "scene.yaml");
  EXPECT_EQ(error.key(), "object.mass_kg");
  EXPECT_EQ(error.line(), 12);
}

TEST(InputError, OmitsUnknownLineAndEmptyParts) {
  EXPECT_STREQ(InputError("a.json", "mu", "must be >= 0").what(), "a.json: mu: must be >= 0");
  EXPECT_STREQ(InputError("", "", "nothing to read").what(), "nothing to read");
}

}  // namespace
}  // namespace holdfast
