#pragma once
/// \file hausdorff_metric.h
/// The "hausdorff" metric (the worked example of docs/extending.md "Adding a metric"): how far the part
/// of the surface that no method may reshape, the faces without a support vertex (H ∪ I ∪ O ∪ Fx),
/// lies from its rest shape. Vertex-sampled symmetric Hausdorff distance, exact for the sampled
/// vertices: max over those faces' deformed vertices of the distance to the rest faces, and over their
/// rest vertices of the distance to the deformed faces, by CGAL AABB trees of the triangles. A lower
/// bound of the continuous Hausdorff distance (a face interior can lie farther than every vertex).
/// Without regions every face counts.

#include <vector>

#include "mesh/mesh.h"

namespace vfsd {

struct HausdorffDistance {
  double deformed_to_rest = 0.0;  ///< max over sampled deformed vertices of the distance to the rest faces
  double rest_to_deformed = 0.0;  ///< max over sampled rest vertices of the distance to the deformed faces
  double max() const { return deformed_to_rest > rest_to_deformed ? deformed_to_rest : rest_to_deformed; }
  int faces = 0;                  ///< faces compared
};

/// The distance between (rest.V, faces) and (deformed, faces) for the faces whose flag is set
/// (`face_selected` empty: all faces). \pre deformed.rows() == rest.V.rows(), all finite.
HausdorffDistance vertex_hausdorff(const Mesh& rest, const Positions& deformed,
                                   const std::vector<unsigned char>& face_selected);

}  // namespace vfsd
