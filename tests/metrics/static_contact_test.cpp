// Contacts between the moving and the static part (metrics/static_contact.h): the first-contact amount of
// a rigidly swung finger against its static neighbour (analytic), the exclusions (shared vertices,
// contacts present at rest) and the search's bracketing.
#include "metrics/static_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "mesh/builtin.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

/// The two-finger comb of experiments/scenarios/finger_thumb_contact.json, built here (no files): fingers
/// x ∈ [0.2, 0.4] and [0.6, 0.8], y ∈ [−1, 0], z ∈ [0, 0.2]; loops around the right one at y = −0.45
/// (inner) and −0.25 (outer); joint (0.7, −0.35, 0.1); rotation about −z by `angle_deg`.
std::shared_ptr<Problem> two_finger_problem(double angle_deg) {
  const auto rect = [](double y) {
    std::ostringstream os;
    const double c[4][2] = {{0.6, 0.0}, {0.8, 0.0}, {0.8, 0.2}, {0.6, 0.2}};
    os << "[";
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k) {
        const double t = k / 4.0;
        const double* a = c[i];
        const double* b = c[(i + 1) % 4];
        os << (i + k ? "," : "") << "[" << a[0] + (b[0] - a[0]) * t << "," << y << "," << a[1] + (b[1] - a[1]) * t
           << "]";
      }
    return os.str() + "]";
  };
  std::ostringstream j;
  j << R"({"name":"two_fingers","mesh":"builtin:comb?length=1&spine_height=0.3&thickness=0.2&tooth_length=1&)"
    << R"(tooth_width=0.2&tooth_gap=0.2&margin=0.2&resolution=40","boundaries":{"k":2,"inner":{"points":)"
    << rect(-0.45) << R"(,"threshold":0.015,"weight":1},"outer":{"points":)" << rect(-0.25)
    << R"(,"threshold":0.015,"weight":1}},"handle":{"knob":[0.7,-1.0,0.1],"joint":[0.7,-0.35,0.1]},)"
    << R"("motion":{"type":"rotate","axis":[0,0,-1],"angle_deg":)" << angle_deg << "}}";
  return build_problem(parse_scenario(j.str(), ""));
}

/// H ∪ I carried rigidly by T_λ, S, O and Fx at rest (the support above the joint would swing the other
/// way through the outer band if it were carried rigidly too).
PositionsAt rigid_finger(const Problem& p) {
  return [&p](double a) {
    Positions X = p.rest.V;
    for (int v = 0; v < p.rest.num_vertices(); ++v)
      if (p.regions.is_rigid(v)) X.row(v) = p.rigid_target(v, a).transpose();
    return X;
  };
}

TEST(StaticContact, RigidFingerMeetsItsNeighbourAtTheAnalyticAmount) {
  const auto p = two_finger_problem(45.0);
  const StaticContactChecker checker(p->rest, p->regions);
  EXPECT_GT(checker.moving_faces(), 0);
  EXPECT_GT(checker.static_faces(), 0);
  EXPECT_EQ(checker.rest_contacts(), 0);
  EXPECT_TRUE(checker.contacts(p->rest.V).empty());  // the band's shared vertices do not count
  const ContactSettings settings;
  const ContactSearch s = search_first_contact(checker, rigid_finger(*p), 1.0, settings);
  ASSERT_TRUE(s.contact);
  // The lowest inner corner (−0.1, −0.65) from the joint reaches the neighbour's face x = 0.4 (−0.3 from
  // the joint) when 0.1 cos θ + 0.65 sin θ = 0.3.
  const double r = std::hypot(0.1, 0.65), phi0 = std::atan2(0.1, 0.65);
  const double theta = std::asin(0.3 / r) - phi0;
  const double expected = theta / (45.0 * M_PI / 180.0);
  const double bracket = settings.step * std::ldexp(1.0, -settings.bisections);
  EXPECT_NEAR(s.lambda_star, expected, 2 * bracket + 1e-9);
  EXPECT_LE(s.lambda_safe, s.lambda_star);
  EXPECT_LE(s.lambda_star - s.lambda_safe, bracket * (1 + 1e-9));
  EXPECT_EQ(s.evaluations, static_cast<int>(std::ceil(expected / settings.step)) + settings.bisections);
  EXPECT_TRUE(checker.contacts(rigid_finger(*p)(s.lambda_safe)).empty());
  EXPECT_FALSE(checker.contacts(rigid_finger(*p)(s.lambda_star)).empty());
  EXPECT_EQ(checker.face_regions(s.first.static_face), "fixed");
  EXPECT_NE(checker.face_regions(s.first.moving_face).find("handle"), std::string::npos);
  // Where: on the neighbour's face x = 0.4, near the finger tip.
  EXPECT_NEAR(s.first.point.x(), 0.4, 1e-3);
  EXPECT_LT(s.first.point.y(), -0.9);
  EXPECT_EQ(s.pairs_at_amount, -1);  // the search stops at the first contact
  const nlohmann::json j = contact_json(checker, s);
  EXPECT_EQ(j["faces"][1].get<int>(), s.first.static_face);
  EXPECT_NE(describe_contact(checker, s).find("meets static face"), std::string::npos);
}

TEST(StaticContact, NoContactWhenTheFingerSwingsAway) {
  const auto p = two_finger_problem(-45.0);  // away from the neighbour, into open space
  const StaticContactChecker checker(p->rest, p->regions);
  const ContactSearch s = search_first_contact(checker, rigid_finger(*p), 1.0);
  EXPECT_FALSE(s.contact);
  EXPECT_EQ(s.pairs_at_amount, 0);
  EXPECT_EQ(s.evaluations, 32);
  EXPECT_DOUBLE_EQ(s.lambda_star, 1.0);
}

TEST(StaticContact, ContactsPresentAtRestAreExcluded) {
  // Two unit boxes sharing the plane x = 1 (touching at rest, no shared vertex): box A moving, B static.
  Mesh a = make_box({.size_x = 1, .size_y = 1, .size_z = 1, .nx = 2, .ny = 2, .nz = 2});
  const Eigen::Index na = a.V.rows();
  Mesh m;
  m.V.resize(2 * na, 3);
  m.F.resize(2 * a.F.rows(), 3);
  m.V.topRows(na) = a.V;
  m.V.bottomRows(na) = a.V.rowwise() + Eigen::RowVector3d(1.0, 0.0, 0.0);
  m.F.topRows(a.F.rows()) = a.F;
  m.F.bottomRows(a.F.rows()) = a.F.array() + static_cast<int>(na);
  Regions reg;
  reg.labels.assign(static_cast<std::size_t>(2 * na), Region::Fixed);
  for (Eigen::Index v = 0; v < na; ++v) reg.labels[v] = Region::Support;
  const StaticContactChecker checker(m, reg);
  EXPECT_GT(checker.rest_contacts(), 0);
  EXPECT_TRUE(checker.contacts(m.V).empty());
  // Pulled apart: nothing. Pushed in by 0.8·λ: the pairs along x = 1 touch at rest and stay excluded; the
  // first new pairs appear when A's faces reach the next column of B (x = 1.5) or B's face x = 1 is reached
  // by A's first column (x = 0.5), both at a shift of 0.5: λ* = 0.625.
  const auto shifted = [&](double dx) {
    return [&m, na, dx](double l) {
      Positions X = m.V;
      X.topRows(na).col(0).array() += dx * l;
      return X;
    };
  };
  EXPECT_FALSE(search_first_contact(checker, shifted(-0.5), 1.0).contact);
  const ContactSettings settings;
  const ContactSearch in = search_first_contact(checker, shifted(0.8), 1.0, settings);
  ASSERT_TRUE(in.contact);
  EXPECT_NEAR(in.lambda_star, 0.625, 2 * settings.step * std::ldexp(1.0, -settings.bisections));
  EXPECT_EQ(checker.face_regions(in.first.moving_face), "support");
  EXPECT_EQ(checker.face_regions(in.first.static_face), "fixed");
}

TEST(StaticContact, SettingsAreValidated) {
  EXPECT_THROW((ContactSettings{.step = 0.0}).validate(), InvalidInput);
  EXPECT_THROW((ContactSettings{.bisections = -1}).validate(), InvalidInput);
  EXPECT_THROW((ContactSettings{.margin = 1.0}).validate(), InvalidInput);
  EXPECT_NO_THROW(ContactSettings{}.validate());
}

}  // namespace
}  // namespace vfsd
