// The lane-batched DOPRI5 against the scalar integrator (issue 8: the optimised path changes no result
// beyond its tolerance, and is independent of batch composition).
#include "deform/lane_driver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "deform/problem_field.h"
#include "deform/reference_error.h"
#include "deform/vfsd_deformer.h"
#include "field/deformation_field.h"
#include "support/path_line_failures.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

// The test cylinder's support path lines and its field kernel, for calling integrate_path_lines directly.
struct Batch {
  std::shared_ptr<Problem> P = test::cylinder_problem();
  DeformationField field = make_vfsd_field(*P, 1.0);
  FieldKernel kernel{field};
  std::vector<int> support = P->regions.vertices(Region::Support);
  int n = static_cast<int>(support.size());
};

TEST(LaneDriver, MatchesScalarDeformerWithinTolerance) {
  for (const char* motion : {R"({"type":"rotate","axis":[1,0,0],"angle_deg":90})", R"({"type":"translate","offset":[0,0.8,0.4]})"}) {
    const auto P = test::cylinder_problem({.motion = motion});
    VfsdDeformer scalar({.vectorized = false});
    scalar.prepare(P);
    const DeformResult a = scalar.deform(1.0);
    for (KernelPath path : {KernelPath::Fastest, KernelPath::Double, KernelPath::Portable}) {
      VfsdDeformer batched({.vectorized = true, .kernel = path});
      batched.prepare(P);
      const DeformResult b = batched.deform(1.0);
      const std::string code = batched.backend_info().at(0).second;
      std::vector<double> diff;
      for (int v : P->regions.vertices(Region::Support)) diff.push_back((a.positions.row(v) - b.positions.row(v)).norm());
      std::sort(diff.begin(), diff.end());
      // The double paths evaluate the same field with different rounding (1e-14 relative); a flipped
      // accept/reject decision moves a path line by at most its global error (≤ 150·atol, see
      // integrator_test). Single-precision segment sums perturb v by about 1e-6 relative: the median path
      // line moves by up to about 0.1·atol (measured 0.018·atol), and since both results are within their
      // global error of the exact flow, the worst differs by at most twice that (measured 138·atol).
      const bool single = code.size() > 7 && code.compare(code.size() - 7, 7, "-single") == 0;
      const double median_tol = single ? 0.1 : 1e-3, max_tol = single ? 300.0 : 150.0;
      EXPECT_LT(diff.back(), max_tol * P->integration.atol) << motion << " " << code;
      EXPECT_LT(diff[diff.size() / 2], median_tol * P->integration.atol) << motion << " " << code;
      std::printf("  %s %s: median %.3g atol, max %.3g atol\n", code.c_str(), motion,
                  diff[diff.size() / 2] / P->integration.atol, diff.back() / P->integration.atol);
      EXPECT_EQ(b.integration->band_violations, 0);
      // Rigid and fixed vertices are produced by the same code in both.
      for (int v = 0; v < P->rest.num_vertices(); ++v) {
        if (P->regions.labels[v] != Region::Support) {
          EXPECT_EQ(a.positions.row(v), b.positions.row(v));
        }
      }
    }
  }
}

TEST(LaneDriver, ResultDoesNotDependOnBatchComposition) {
  const Batch b;
  const std::shared_ptr<Problem>& P = b.P;
  const std::vector<int>& support = b.support;
  const FieldKernel& kernel = b.kernel;
  const int n = b.n;
  Positions whole = P->rest.V, pieces = P->rest.V;
  std::vector<PathStats> s1(n), s2(n);
  std::vector<unsigned char> v1(n), v2(n);
  integrate_path_lines(kernel, P->integration, P->rest.V, support, 0, n, whole, s1, v1);
  // Odd-sized pieces put every path line into a different lane and with different neighbours.
  for (int begin = 0; begin < n; begin += 13)
    integrate_path_lines(kernel, P->integration, P->rest.V, support, begin, std::min(n, begin + 13), pieces, s2, v2);
  EXPECT_TRUE((whole.array() == pieces.array()).all());
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(s1[i].accepted, s2[i].accepted);
    EXPECT_EQ(s1[i].evaluations, s2[i].evaluations);
  }
}

// The lane driver's failures name the vertex and the time, as integrate_dopri5's do.
TEST(LaneDriver, FailuresNameTheVertex) {
  const Batch b;
  const std::shared_ptr<Problem>& P = b.P;
  const std::vector<int>& support = b.support;
  auto message = [&](const IntegratorSettings& s, const Positions& rest) {
    return test::lane_failure(b.kernel, s, rest, support);  // the whole support: the failing vertex is named
  };
  IntegratorSettings few = P->integration;
  few.max_steps = 2;
  EXPECT_NE(message(few, P->rest.V).find("more than 2 steps before t = 1 for vertex "), std::string::npos)
      << message(few, P->rest.V);
  IntegratorSettings steep = P->integration;
  steep.atol = 1e-14, steep.h_min = 0.05;  // the first step (0.1) is rejected and shrinks below h_min
  EXPECT_NE(message(steep, P->rest.V).find("below h_min 0.05 at t = 0 for vertex "), std::string::npos)
      << message(steep, P->rest.V);
  Positions broken = P->rest.V;
  const int bad = support[b.n / 2];
  broken(bad, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(P->integration, broken).find("non-finite state at t = 0 for vertex " + std::to_string(bad) + " "),
            std::string::npos)
      << message(P->integration, broken);
}

// One wording for every integrator (path_line_failure): the lane driver's message is the scalar
// integrator's, word for word, for each failure (the GLSL decoding joins them in path_line_status_test).
TEST(LaneDriver, FailuresWordedAsTheScalarIntegrator) {
  const Batch b;
  const int vertex = b.support[b.n / 3];
  for (const auto f : {test::ProvokedFailure::NonFinite, test::ProvokedFailure::StepBelowHmin,
                       test::ProvokedFailure::TooManySteps}) {
    const IntegratorSettings s = test::provoking_settings(b.P->integration, f);
    const Positions rest = test::provoking_rest(b.P->rest.V, f, vertex);
    const std::string scalar = test::scalar_failure(b.field, s, rest, vertex);
    EXPECT_NE(scalar.find(" for vertex " + std::to_string(vertex) + " "), std::string::npos) << scalar;
    EXPECT_EQ(test::lane_failure(b.kernel, s, rest, vertex), scalar);
  }
}

TEST(LaneDriver, AccurateAgainstRk4Reference) {
  // Issue 8's accuracy target: final positions within 1e-5 × bbox diagonal of RK4 with many steps.
  // Every support vertex is compared (samples miss the worst path lines, reference_error.h). The
  // Table 1 tolerance 3e-8 meets the target with every kernel code.
  const auto P = test::cylinder_problem({.integration = R"({"method":"dopri5","tolerance":3e-8})"});
  for (KernelPath path : {KernelPath::Fastest, KernelPath::Double, KernelPath::Portable}) {
    VfsdDeformer d({.kernel = path});
    d.prepare(P);
    const DeformResult r = d.deform(1.0);
    const ReferenceError e = vfsd_reference_error(*P, 1.0, r.positions, {.rk4_steps = 2000});
    EXPECT_EQ(e.samples, static_cast<int>(P->regions.count(Region::Support)));
    EXPECT_LT(e.max_relative, 1e-5) << d.backend_info().at(0).second;
    std::printf("  %s: %.3g\n", d.backend_info().at(0).second.c_str(), e.max_relative);
  }
}

}  // namespace
}  // namespace vfsd
