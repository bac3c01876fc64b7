// The method registry: the names and their order (what `vfsd compare` runs and experiments name), that
// every entry builds the deformer it names, unique names and aliases, kinds, options and the errors.
#include "methods/method_registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "core/errors.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string invalid_input_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

/// The entry's deformer, or nullptr (printed) when its backend cannot start on this machine (no GL context).
std::unique_ptr<Deformer> make_or_skip(const std::string& name) {
  try {
    return make_deformer(name, {.threads = 1});
  } catch (const BackendUnavailable& e) {
    std::printf("%s skipped: %s\n", name.c_str(), e.what());
    return nullptr;
  }
}

TEST(MethodRegistry, NamesAreTheMethodsOfThisBuildInCompareOrder) {
  std::vector<std::string> expected = {"vfsd"};
#ifdef VFSD_HAVE_GPU
  expected.push_back("vfsd-glsl");
#endif
  expected.push_back("vfsd-refined");
#ifdef VFSD_HAVE_BASELINES
  for (const char* n : {"membrane", "thin-plate", "minimal-variation", "lse", "arap", "sr-arap", "spokes-rims", "kelvinlet", "kelvinlet-brush",
                        "rigid-handle"})
    expected.push_back(n);
#endif
  EXPECT_EQ(method_names(), expected);
}

TEST(MethodRegistry, EveryNameAndAliasBuildsTheDeformerItNames) {
  for (const MethodInfo& info : method_registry()) {
    if (!info.available) continue;  // see UnavailableBackendsAreKnownButNotListed
    std::vector<std::string> names = info.aliases;
    names.insert(names.begin(), info.name);
    for (const auto& name : names) {
      const auto d = make_or_skip(name);
      if (!d) continue;
      if (info.name == "vfsd-glsl") {
        EXPECT_EQ(d->method(), "vfsd");
        EXPECT_EQ(d->backend(), "glsl");
      } else {
        EXPECT_EQ(d->method(), info.name) << name;
        EXPECT_EQ(d->backend(), "cpu") << name;
      }
      // What code that holds only a deformer learns about it agrees with the table.
      EXPECT_EQ(method_kind(d->method()), info.kind) << name;
    }
  }
}

TEST(MethodRegistry, NamesAndAliasesAreUnique) {
  std::set<std::string> seen;
  for (const MethodInfo& info : method_registry()) {
    EXPECT_FALSE(info.name.empty());
    EXPECT_FALSE(info.summary.empty()) << info.name;
    EXPECT_TRUE(info.make) << info.name;
    EXPECT_TRUE(seen.insert(info.name).second) << info.name;
    for (const auto& a : info.aliases) EXPECT_TRUE(seen.insert(a).second) << a << " (alias of " << info.name << ")";
  }
}

TEST(MethodRegistry, FindMethodByNameAndAlias) {
  for (const MethodInfo& info : method_registry()) {
    EXPECT_EQ(find_method(info.name), &info);
    for (const auto& a : info.aliases) EXPECT_EQ(find_method(a), &info) << a;
  }
#ifdef VFSD_HAVE_BASELINES
  ASSERT_NE(find_method("biharmonic"), nullptr);
  EXPECT_EQ(find_method("biharmonic")->name, "thin-plate");
  EXPECT_EQ(make_deformer("harmonic", {})->method(), "membrane");
#endif
  EXPECT_EQ(find_method("no-such-method"), nullptr);
  EXPECT_EQ(find_method(""), nullptr);
}

TEST(MethodRegistry, UnknownNamesAreInvalidInputListingTheValidNames) {
  const std::string expected = "unknown method 'no-such-method' (valid: " + joined(method_names()) + ")";
  EXPECT_EQ(invalid_input_of([] { make_deformer("no-such-method", {}); }), expected);
  EXPECT_EQ(invalid_input_of([] { method_kind("no-such-method"); }), expected);
  EXPECT_EQ(invalid_input_of([] { is_space_deformation("no-such-method"); }), expected);
}

TEST(MethodRegistry, UnavailableBackendsAreKnownButNotListed) {
#ifdef VFSD_HAVE_GPU
  const std::string valid = "cpu, glsl";
#else
  const std::string valid = "cpu";
  // The build lacks the GLSL backend: vfsd-glsl is not listed, but asking for it names the backend.
  EXPECT_EQ(invalid_input_of([] { make_deformer("vfsd-glsl", {}); }),
            "method 'vfsd-glsl': backend 'glsl' is not available in this build (valid: cpu)");
  EXPECT_EQ(invalid_input_of([] { make_deformer("vfsd", {.backend = "glsl"}); }),
            "method 'vfsd': backend 'glsl' is not available in this build (valid: cpu)");
#endif
  EXPECT_EQ(invalid_input_of([] { make_deformer("vfsd", {.backend = "cuda"}); }),
            "method 'vfsd': backend 'cuda' is not available in this build (valid: " + valid + ")");
  const std::vector<std::string> names = method_names();
  for (const MethodInfo& info : method_registry())
    EXPECT_EQ(std::ranges::find(names, info.name) != names.end(), info.available) << info.name;
}

TEST(MethodRegistry, KindsSeparateTheSpaceDeformationFromTheSurfaceSolves) {
  EXPECT_EQ(method_kind("vfsd"), MethodKind::SpaceDeformation);
  EXPECT_TRUE(is_space_deformation("vfsd"));
  EXPECT_EQ(method_kind("vfsd-glsl"), MethodKind::SpaceDeformation);
  EXPECT_STREQ(method_kind_name(MethodKind::SpaceDeformation), "space_deformation");
  EXPECT_STREQ(method_kind_name(MethodKind::SurfaceSolve), "surface_solve");
#ifdef VFSD_HAVE_BASELINES
  for (const char* n : {"membrane", "thin-plate", "minimal-variation", "lse", "arap", "sr-arap", "spokes-rims", "kelvinlet", "kelvinlet-brush",
                        "rigid-handle"}) {
    EXPECT_EQ(method_kind(n), MethodKind::SurfaceSolve) << n;
    EXPECT_FALSE(is_space_deformation(n)) << n;
  }
#endif
}

TEST(MethodRegistry, OptionsNameOnlyRealMethodOptionsFields) {
  const std::vector<std::string>& real = method_option_names();
  EXPECT_EQ(real, (std::vector<std::string>{"threads", "backend", "preflight", "precision", "steps", "refine"}));
  for (const MethodInfo& info : method_registry()) {
    std::set<std::string> seen;
    for (const auto& o : info.options) {
      EXPECT_NE(std::ranges::find(real, o), real.end()) << info.name << ": '" << o << "' is no MethodOptions field";
      EXPECT_TRUE(seen.insert(o).second) << info.name << ": '" << o << "' twice";
    }
  }
  EXPECT_EQ(find_method("vfsd")->options, (std::vector<std::string>{"threads", "backend", "preflight", "precision"}));
  EXPECT_EQ(find_method("vfsd-refined")->options,
            (std::vector<std::string>{"threads", "backend", "preflight", "precision", "refine"}));
}

// Every surface solve leaves O ∪ Fx exactly in place and puts H ∪ I exactly on T(x): the shared
// constraints that make the methods comparable.
TEST(MethodRegistry, EverySurfaceSolveHonoursTheConstraints) {
  const auto p = test::cylinder_problem({.segments = 16, .rings = 20});
  int solves = 0;
  for (const MethodInfo& info : method_registry()) {
    if (info.kind != MethodKind::SurfaceSolve) continue;
    ++solves;
    auto d = make_deformer(info.name, {.threads = 1});
    d->prepare(p);
    const DeformResult r = d->deform(1.0);
    EXPECT_FALSE(r.integration.has_value()) << info.name;
    for (int v = 0; v < p->rest.num_vertices(); ++v) {
      if (p->regions.is_rigid(v)) {
        ASSERT_EQ((r.positions.row(v).transpose() - p->rigid_target(v, 1.0)).norm(), 0.0) << info.name << " " << v;
      } else if (p->regions.labels[v] != Region::Support) {
        ASSERT_EQ((r.positions.row(v) - p->rest.V.row(v)).norm(), 0.0) << info.name << " " << v;
      }
    }
  }
#ifdef VFSD_HAVE_BASELINES
  EXPECT_EQ(solves, 10);
#else
  EXPECT_EQ(solves, 0);
#endif
}

}  // namespace
}  // namespace vfsd
