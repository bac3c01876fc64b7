#include "core/errors.h"

#include <gtest/gtest.h>

namespace vfsd {
namespace {

TEST(Errors, CheckThrowsInvalidInputWithStreamedValues) {
  try {
    VFSD_CHECK(1 + 1 == 3, "key 'a.b': must be ", 3, ", got ", 2.5);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(), "key 'a.b': must be 3, got 2.5");
  }
  EXPECT_NO_THROW(VFSD_CHECK(true, "never"));
}

TEST(Errors, HierarchyMatchesTheStandardCategories) {
  EXPECT_THROW(throw InvalidInput("x"), std::invalid_argument);
  EXPECT_THROW(throw IoError("x"), std::runtime_error);
  EXPECT_THROW(throw SolverFailure("x"), std::runtime_error);
  EXPECT_THROW(throw BackendUnavailable("x"), std::runtime_error);
  EXPECT_THROW(VFSD_ASSERT(false), std::logic_error);
}

}  // namespace
}  // namespace vfsd
