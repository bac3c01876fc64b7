#include "core/json_path.h"

#include <gtest/gtest.h>

namespace vfsd {
namespace {

TEST(JsonPath, FindsNestedKeysAndMissesCleanly) {
  const auto j = nlohmann::json::parse(R"({"a":{"b":{"c":3}},"x":[1,2],"n":null})");
  ASSERT_NE(json_at_path(j, "a.b.c"), nullptr);
  EXPECT_EQ(*json_at_path(j, "a.b.c"), 3);
  EXPECT_EQ(json_at_path(j, "a.b")->size(), 1u);
  EXPECT_EQ(json_at_path(j, ""), &j);
  EXPECT_EQ(json_at_path(j, "a.q"), nullptr);
  EXPECT_EQ(json_at_path(j, "a.b.c.d"), nullptr);  // 3 is not an object
  EXPECT_EQ(json_at_path(j, "x.0"), nullptr);      // arrays are not indexed by this syntax
  ASSERT_NE(json_at_path(j, "n"), nullptr);
  EXPECT_TRUE(json_at_path(j, "n")->is_null());
  EXPECT_EQ(json_at_path(j, "a..c"), nullptr);
}

}  // namespace
}  // namespace vfsd
