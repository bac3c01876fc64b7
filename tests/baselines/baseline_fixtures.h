#pragma once
// Problems shared by the baseline tests: the paper-style cylinder scenario (parsed JSON, classified
// regions) and hand-built problems on grids and cylinders with labels chosen by coordinate.
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>
#include <string>

#include "deform/problem.h"
#include "mesh/builtin.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"
#include "support/scenarios.h"

namespace vfsd::test {

/// builtin cylinder (R 1, height 4), inner octagon at z 3.4, outer at 0.6, thresholds 0.1, knob
/// [0,0,4], joint [0,0,2]; `motion` is the scenario's motion JSON (the shared fixture of tests/support).
inline std::shared_ptr<Problem> cylinder_scenario(const std::string& motion, int segments = 32, int rings = 40) {
  return cylinder_problem({.segments = segments, .rings = rings, .motion = motion});
}
inline const char* kBend90 = R"({"type":"rotate","axis":[1,0,0],"angle_deg":90})";
inline const char* kTranslate = R"({"type":"translate","offset":[0,0.8,0.4]})";

/// A problem with hand-chosen labels (no boundaries: only the constraint-based methods use it).
inline std::shared_ptr<Problem> hand_problem(Mesh mesh, const std::function<Region(int)>& label, RigidMotion motion) {
  auto p = std::make_shared<Problem>();
  p->name = "hand";
  p->adjacency = vertex_adjacency(mesh.F, mesh.num_vertices());
  p->bbox_diagonal = bounding_box_diagonal(mesh.V);
  p->regions.labels.resize(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    p->regions.labels[v] = label(v);
    ++p->regions.counts[static_cast<int>(p->regions.labels[v])];
  }
  p->rest = std::move(mesh);
  p->motion = motion;
  return p;
}

/// nx × ny grid over [0, lx] × [0, ly] with height z = h(x, y), counter-clockwise seen from +z.
inline Mesh grid_mesh(int nx, int ny, double lx, double ly, const std::function<double(double, double)>& h) {
  Mesh m;
  m.V.resize(nx * ny, 3);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = lx * i / (nx - 1), y = ly * j / (ny - 1);
      m.V.row(j * nx + i) << x, y, h(x, y);
    }
  m.F.resize(2 * (nx - 1) * (ny - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

}  // namespace vfsd::test
