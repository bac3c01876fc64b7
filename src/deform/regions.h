#pragma once
/// \file regions.h
/// Piecewise classification of the rest mesh (docs/method.md §4f, paper Sec. 3.3): handle H, inner band I,
/// support S, outer band O and fixed part Fx. Every method is compared on the same labels.

#include <array>
#include <string>
#include <vector>

#include "field/polygon_distance.h"
#include "mesh/mesh.h"

namespace vfsd {

enum class Region : unsigned char { Handle = 0, InnerBand = 1, Support = 2, OuterBand = 3, Fixed = 4 };

/// "handle", "inner_band", "support", "outer_band", "fixed" (the report and CSV names).
const char* region_name(Region r);

/// H ∪ I: moved rigidly by T_λ.
inline bool moves_rigidly(Region r) { return r == Region::Handle || r == Region::InnerBand; }
/// O ∪ Fx: left at rest.
inline bool stays_fixed(Region r) { return r == Region::OuterBand || r == Region::Fixed; }

struct Regions {
  std::vector<Region> labels;   ///< one label per vertex
  int knob_vertex = -1;         ///< the vertex nearest the knob point (seed of H)
  std::array<int, 5> counts{};  ///< vertices per region, indexed by Region

  int count(Region r) const { return counts[static_cast<int>(r)]; }
  /// Vertex indices of one region, ascending.
  std::vector<int> vertices(Region r) const;
  /// True for H ∪ I (moved rigidly).
  bool is_rigid(int v) const { return moves_rigidly(labels[v]); }
};

/// The two boundaries as the classification sees them (rest positions, t = 0).
struct BoundaryTubes {
  const PolygonDistance* inner = nullptr;
  const PolygonDistance* outer = nullptr;
  double t_inner = 0.0;
  double t_outer = 0.0;
};

/// Classifies every vertex. I = {d_i ≤ t_i}, O = {d_o ≤ t_o}, H = BFS from the knob vertex avoiding
/// I ∪ O, S = BFS from I avoiding O ∪ H, Fx = the rest.
/// \throw InvalidInput (message says which check failed, with vertex indices and positions) when:
///   a band is empty; the bands overlap (a vertex in both tubes); the knob vertex lies on a band; the
///   inner band does not separate (H reaches O); a band leaks (a mesh edge crosses a tube with neither
///   end inside it, so the BFS jumps the band); a triangle mixes H/S, S/Fx or H/Fx.
Regions classify_regions(const Mesh& mesh, const std::vector<std::vector<int>>& adjacency,
                         const BoundaryTubes& tubes, const Eigen::Vector3d& knob);

}  // namespace vfsd
