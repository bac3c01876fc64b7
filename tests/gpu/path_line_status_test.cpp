// The GLSL status decoding (no GL context needed): the shader's failures are worded as the scalar
// integrator's and the lane driver's, word for word (one vocabulary, path_line_failure).
#include "gpu/path_line_status.h"

#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"
#include "deform/problem_field.h"
#include "support/path_line_failures.h"
#include "support/scenarios.h"

namespace vfsd::gpu {
namespace {

TEST(PathLineStatus, MessagesAreTheIntegratorsWordForWord) {
  const auto P = test::cylinder_problem();
  const DeformationField field = make_vfsd_field(*P, 1.0);
  const FieldKernel kernel(field);
  const std::vector<int> support = P->regions.vertices(Region::Support);
  const int vertex = support[support.size() / 3];
  struct Case {
    test::ProvokedFailure failure;
    unsigned status;
    double step;  // the shrunk step the shader reports (out_pos.x) for kStatusHmin: h0 = 0.1 times factor 0.2
  };
  for (const Case& c : {Case{test::ProvokedFailure::NonFinite, kStatusNonFinite, 0.0},
                        Case{test::ProvokedFailure::StepBelowHmin, kStatusHmin, 0.1 * 0.2},
                        Case{test::ProvokedFailure::TooManySteps, kStatusMaxSteps, 0.0}}) {
    const IntegratorSettings s = test::provoking_settings(P->integration, c.failure);
    const Positions rest = test::provoking_rest(P->rest.V, c.failure, vertex);
    const std::string scalar = test::scalar_failure(field, s, rest, vertex);
    EXPECT_EQ(test::lane_failure(kernel, s, rest, vertex), scalar);
    // Every provoked failure is stuck at t = 0 (out_pos.w); bit 8 (band) does not disturb the outcome.
    EXPECT_EQ(path_line_status_message(c.status | (1u << 8), {0.0, vertex, c.step}, s), scalar);
  }
}

TEST(PathLineStatus, SuccessBandAndUnknownOutcome) {
  const IntegratorSettings s;
  EXPECT_EQ(path_line_status_message(kStatusOk, {1.0, 3}, s), "");
  EXPECT_EQ(path_line_status_failure(kStatusOk | (1u << 8), 3), std::nullopt);
  EXPECT_TRUE(path_line_band_violation(kStatusOk | (1u << 8)));
  EXPECT_FALSE(path_line_band_violation(kStatusMaxSteps));
  try {
    path_line_status_message(7u, {0.5, 42}, s);
    FAIL() << "no exception";
  } catch (const SolverFailure& e) {
    EXPECT_NE(std::string(e.what()).find("unknown path-line status 7 at vertex 42"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfsd::gpu
