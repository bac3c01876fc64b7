#pragma once
/// \file fuzz_contracts.h
/// What the parsers promise for arbitrary input, shared by the libFuzzer targets (tests/fuzz/*.cpp) and the
/// GoogleTest that replays the seed corpora and every earlier finding (tests/reliability/fuzz_replay_test.cpp).
///
/// Each contract feeds one input to a parser and returns normally when the parser either accepted it with
/// its documented invariants intact or refused it with vfsd::InvalidInput / vfsd::IoError (exit code 2 in
/// the `vfsd` tool). A broken invariant throws ContractViolation; any other exception escapes as it is.
/// Both are findings: libFuzzer reports the uncaught exception as a crash, the GoogleTest as a failure.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "mesh/io.h"
#include "mesh/validate.h"
#include "scenario/scenario.h"
#if __has_include("sweep/experiment_spec.h") && !defined(VFSD_FUZZ_NO_EXPERIMENTS)
#include "sweep/experiment_spec.h"
#define VFSD_FUZZ_HAVE_EXPERIMENTS 1
#endif

namespace vfsd::fuzz {

struct ContractViolation : std::logic_error {
  using std::logic_error::logic_error;
};

inline void require(bool ok, const std::string& what) {
  if (!ok) throw ContractViolation("contract violated: " + what);
}

// ---- mesh readers ---------------------------------------------------------------------------------

inline void check_mesh(const Mesh& m) {
  require(m.num_vertices() > 0 && m.num_faces() > 0, "read_mesh returned an empty mesh");
  require(m.V.allFinite(), "read_mesh returned a non-finite coordinate");
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      require(m.F(f, c) >= 0 && m.F(f, c) < m.num_vertices(), "read_mesh returned an out-of-range index");
  const MeshReport r = analyze_mesh(m);
  require(r.vertices == m.num_vertices() && r.faces == m.num_faces(), "analyze_mesh counts differ");
  (void)vertex_adjacency(m.F, m.num_vertices());
}

/// Writes the bytes to `dir`/input.EXT for every supported extension and reads each back with read_mesh.
inline void mesh_reader_contract(const std::uint8_t* data, std::size_t size, const std::filesystem::path& dir) {
  for (const char* ext : {".off", ".obj", ".ply", ".stl"}) {
    const std::filesystem::path path = dir / (std::string("input") + ext);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    require(f != nullptr, "cannot create " + path.string());
    const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
    std::fclose(f);
    require(written, "cannot write " + path.string());
    try {
      check_mesh(read_mesh(path));
    } catch (const InvalidInput& e) {
      require(std::string(e.what()).find(path.string()) != std::string::npos,
              std::string("read_mesh message does not name the file: ") + e.what());
    } catch (const IoError&) {
    }
  }
}

// ---- scenario parser ------------------------------------------------------------------------------

inline void check_boundary(const BoundarySpec& b) {
  require(b.points.size() >= 3, "boundary with fewer than 3 points accepted");
  for (const auto& p : b.points) require(p.allFinite(), "non-finite boundary point accepted");
  require(b.threshold > 0.0 && std::isfinite(b.threshold), "threshold not positive and finite");
  require(b.weight > 0.0 && std::isfinite(b.weight), "weight not positive and finite");
}

inline bool same_boundary(const BoundarySpec& a, const BoundarySpec& b) {
  if (a.points.size() != b.points.size() || a.threshold != b.threshold || a.weight != b.weight) return false;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if (a.points[i] != b.points[i]) return false;
  return true;
}

/// parse_scenario accepts with the documented invariants or refuses with InvalidInput; an accepted
/// scenario round-trips through scenario_to_json.
inline void scenario_contract(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Scenario s;
  try {
    s = parse_scenario(text, "fuzz/scenario.json");
  } catch (const InvalidInput& e) {
    require(std::string(e.what()).rfind("fuzz/scenario.json: ", 0) == 0,
            std::string("parse_scenario message does not start with the file name: ") + e.what());
    return;
  }
  check_boundary(s.inner);
  check_boundary(s.outer);
  require(s.k >= 1, "k < 1 accepted");
  require(!s.mesh.empty(), "empty mesh accepted");
  require(s.knob.allFinite(), "non-finite knob accepted");
  require(s.motion.type == MotionType::Translate || s.joint.has_value(), "rotate/twist without a joint accepted");
  require(!s.joint || s.joint->allFinite(), "non-finite joint accepted");
  const Scenario t = parse_scenario(scenario_to_json(s), s.source);
  require(t.name == s.name && t.mesh == s.mesh && t.k == s.k && same_boundary(s.inner, t.inner) &&
              same_boundary(s.outer, t.outer) && t.knob == s.knob && t.joint == s.joint &&
              t.motion.type == s.motion.type && t.motion.axis == s.motion.axis &&
              t.motion.angle_deg == s.motion.angle_deg && t.motion.offset == s.motion.offset &&
              t.motion.knob_to == s.motion.knob_to && t.motion.quadratic_twist == s.motion.quadratic_twist &&
              t.integration.method == s.integration.method && t.integration.tolerance == s.integration.tolerance &&
              t.integration.steps == s.integration.steps,
          "scenario_to_json does not round-trip");
}

// ---- experiment parser ----------------------------------------------------------------------------

#ifdef VFSD_FUZZ_HAVE_EXPERIMENTS
/// parse_experiment accepts with the documented invariants or refuses with InvalidInput. It resolves
/// paths but opens no file.
inline void experiment_contract(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sweep::ExperimentSpec spec;
  try {
    spec = sweep::parse_experiment(text, "fuzz/experiment.json");
  } catch (const InvalidInput& e) {
    require(std::string(e.what()).rfind("fuzz/experiment.json: ", 0) == 0,
            std::string("parse_experiment message does not start with the file name: ") + e.what());
    return;
  }
  require(!spec.name.empty(), "empty name accepted");
  require(!spec.scenarios.empty() && !spec.methods.empty() && !spec.amounts.empty(), "empty sweep accepted");
  require(spec.repetitions >= 1 && spec.repetitions <= 1000, "repetitions out of 1..1000 accepted");
  for (double a : spec.amounts) require(std::isfinite(a), "non-finite amount accepted");
  std::set<std::string> labels, methods;
  for (const auto& s : spec.scenarios) require(labels.insert(s.label).second, "duplicate scenario label accepted");
  for (const auto& m : spec.methods) require(methods.insert(m.name).second, "duplicate method accepted");
}
#endif

}  // namespace vfsd::fuzz
