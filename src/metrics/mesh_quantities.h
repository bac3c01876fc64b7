#pragma once
/// \file mesh_quantities.h
/// Per-vertex and per-face quantities of a deformation as named PLY properties (docs/design.md "PLY
/// quantities"; `--ply-quantities` of `vfsd deform`, `vfsd metrics` and `vfsd regions`). One table
/// (mesh_quantities.cpp) lists every quantity: its PLY name, element, type, what it needs and how it is
/// computed. Adding a quantity is one entry there (its computation a lambda over QuantityContext, which
/// caches what several quantities share: the per-face surface distortion, the self-intersections).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deform/problem.h"
#include "mesh/mesh.h"
#include "mesh/ply_properties.h"

namespace vfsd {

/// What the quantities are computed from. Only `rest` is required.
struct QuantityInput {
  const Mesh* rest = nullptr;           ///< the rest mesh
  const Positions* deformed = nullptr;  ///< #V×3 deformed positions over rest->F; nullptr: no deformation
  const Problem* problem = nullptr;     ///< the scenario's problem (regions, motion); nullptr without one
  std::optional<double> amount;         ///< λ of the deformation (with a problem)
  bool space_deformation = false;       ///< the method is a space deformation (VFSD): its flow can be sampled
};

struct SurfaceDistortionFaces;

/// Caches what several quantities of one input share (computed on first use).
class QuantityContext {
 public:
  explicit QuantityContext(const QuantityInput& input);
  ~QuantityContext();
  const QuantityInput& input() const { return input_; }
  /// Per-face surface distortion (metrics/surface_distortion.h). \pre input().deformed.
  const SurfaceDistortionFaces& surface_faces();
  /// 1 for every face in a deformed self-intersection pair that is not a rest pair; empty when CGAL
  /// cannot build the mesh (non-manifold). \pre input().deformed.
  const std::vector<unsigned char>& new_intersection_faces();
  /// Why the last compute() returned no values (set by the quantity that returned them empty).
  std::string unavailable_reason;

 private:
  QuantityInput input_;
  std::unique_ptr<SurfaceDistortionFaces> faces_;
  std::optional<std::vector<unsigned char>> new_faces_;
};

/// What a quantity needs from QuantityInput.
enum QuantityNeeds : unsigned {
  kNeedsDeformation = 1u << 0,   ///< deformed positions
  kNeedsRegions = 1u << 1,       ///< a problem (its regions)
  kNeedsSpaceMap = 1u << 2,      ///< a problem, an amount and a space deformation (VFSD's flow)
};

/// One entry of the table.
struct MeshQuantity {
  enum class Element { Vertex, Face };
  std::string name;     ///< the PLY property name
  Element element = Element::Vertex;
  PlyType type = PlyType::Float;
  unsigned needs = 0;   ///< QuantityNeeds bits
  std::string summary;  ///< one line for the docs and the help text
  /// One value per vertex (or face). May return an empty vector when the input does not allow it
  /// after all (e.g. self-intersections on a non-manifold mesh): the property is then left out.
  std::function<std::vector<double>(QuantityContext&)> compute;
};

/// Every quantity, in the order of the PLY properties.
const std::vector<MeshQuantity>& mesh_quantity_registry();

/// The properties of every quantity whose needs `input` meets, plus the names left out with the reason.
struct MeshQuantities {
  std::vector<PlyProperty> vertex, face;
  std::vector<std::string> left_out;  ///< "name (reason)"
};
/// \throw InvalidInput for a missing rest mesh, a deformed position count that is not #V or
///        non-finite deformed positions; SolverFailure where VFSD's flow cannot be integrated.
MeshQuantities compute_mesh_quantities(const QuantityInput& input);

/// compute_mesh_quantities(), then write_ply_with_properties() of the deformed mesh (the rest mesh
/// without a deformation). Returns the names left out.
std::vector<std::string> write_quantities_ply(const std::filesystem::path& path, const QuantityInput& input);

}  // namespace vfsd
