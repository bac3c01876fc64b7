#pragma once
/// \file fold_attribution.h
/// Why a deformed mesh folds (docs/method.md §6.14, docs/design.md "attribution_*" keys): every new
/// self-intersecting face pair and every flipped face is attributed with the regions of its faces,
/// whether it touches a face already intersecting at rest, its rest distance to each boundary polygon,
/// the fatness (threshold / loop radius) of the nearer tube and the chord deviation of its edges, and
/// gets one cause, tested in this order:
///   rest_adjacent   a face of it shares a vertex with a face that intersects at rest (the rest mesh
///                   already touches itself there; nothing a deformation method can remove); on a
///                   refined mesh (Problem::face_origin) through the unrefined faces: an unrefined face
///                   it lies in shares a corner with an unrefined face that intersects at rest;
///   collision       a pair of a moving face (a vertex in H ∪ I ∪ S) and a static face (all vertices in
///                   O ∪ Fx) without a shared vertex: the moving part went through the static part
///                   (static_contact.h), which the flow of a space deformation does not prevent;
///   piecewise       (space deformations only) a pair of a face with a handle vertex and a face with a
///                   support vertex, sharing no vertex, where the flow would carry a handle vertex of it
///                   elsewhere than the closed-form T_λ by more than chord_epsilon × the diagonal: H moves
///                   rigidly while S flows (docs/method.md §6.3, b < 1 on the handle side), so T_λ(H) ∪ φ(S)
///                   is not the image of one diffeomorphism and the support can cross the rigid handle
///                   even on a perfectly resolved mesh (a real collision of the moving parts; refinement
///                   does not remove it);
///   discretisation  (space deformations only) the largest chord deviation of its edges exceeds
///                   AttributionSettings::chord_epsilon × the rest bounding-box diagonal: the straight edge
///                   between mapped end points departs from the image of the rest edge under the flow, so
///                   refining the rest mesh where the flow bends (flow-adaptive refinement) removes it;
///   other           everything else (for a surface solve: the method's own fold; for a space deformation:
///                   a fold with well resolved edges).
/// Chord deviation of edge (a, b): |φ(½(a + b)) − ½(φ(a) + φ(b))| with φ(a), φ(b) the deformed vertices
/// and φ the method's map of space (make_vfsd_space_map), 0 for edges that move rigidly or not at all.

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "deform/problem.h"
#include "deform/regions.h"
#include "mesh/mesh.h"
#include "metrics/self_intersections.h"

namespace vfsd {

struct AttributionSettings {
  /// Chord deviation (relative to the rest bounding-box diagonal) above which a fold is discretisation.
  /// Default 1e-3, the refinement's default ε.
  double chord_epsilon = 1e-3;
  /// Folds listed one by one in the JSON (attribution_list; the counts cover all). Default 200.
  int max_listed = 200;
  /// \throw InvalidInput naming the field for chord_epsilon ≤ 0 or non-finite, max_listed < 0.
  void validate() const;
};

enum class FoldCause : unsigned char { RestAdjacent = 0, Collision = 1, Discretisation = 2, Other = 3, Piecewise = 4 };
inline constexpr int kFoldCauses = 5;
/// "rest_adjacent", "collision", "discretisation", "other", "piecewise".
const char* fold_cause_name(FoldCause c);

struct AttributedFold {
  int f = -1;
  int g = -1;                          ///< -1 for a flipped face
  std::string regions_f, regions_g;    ///< "support", "support+outer_band", …; empty without regions
  bool touches_rest = false;           ///< shares a vertex with a face intersecting at rest
  bool shares_vertex = false;          ///< the two faces share a vertex (pairs)
  bool static_pair = false;            ///< one face moving, the other static
  std::optional<double> dist_inner;    ///< min rest distance of its vertices to the inner polygon
  std::optional<double> dist_outer;    ///< … to the outer polygon
  std::optional<double> fatness;       ///< threshold / loop radius of the nearer tube
  std::optional<double> chord_deviation;  ///< max over its edges / bbox diagonal; empty: not a space deformation
  /// Pairs of a handle face and a support face: max |φ(x) − T_λ(x)| / bbox diagonal over the handle
  /// vertices x of the pair; empty otherwise or without a flow.
  std::optional<double> handle_flow_gap;
  FoldCause cause = FoldCause::Other;
};

struct FoldAttribution {
  std::vector<AttributedFold> pairs;    ///< one per new pair, in pair order
  std::vector<AttributedFold> flipped;  ///< one per flipped face, ascending
  std::array<long long, kFoldCauses> pair_counts{};
  std::array<long long, kFoldCauses> flipped_counts{};
  std::map<std::string, long long> pairs_by_regions;  ///< "support|fixed" → count (sorted names)
  std::string chord_null_reason;  ///< why chord deviations are empty; "" when computed
};

/// What the attribution reads.
struct MetricInput;

struct AttributionInput {
  const Mesh* rest = nullptr;
  const Positions* deformed = nullptr;
  const Regions* regions = nullptr;     ///< optional: regions, collisions
  const Problem* problem = nullptr;     ///< optional: tube distances, fatness, the flow
  std::optional<double> amount;         ///< with problem and space_deformation: the flow φ_λ
  bool space_deformation = false;
  const std::vector<FacePair>* rest_pairs = nullptr;  ///< rest intersecting pairs (degenerate (f, f) too)
  const std::vector<FacePair>* new_pairs = nullptr;   ///< new pairs f < g
  const std::vector<int>* flipped_faces = nullptr;    ///< flipped faces
};

/// The attribution input of a metric input (metric.h): meshes, regions, problem, amount and kind; the
/// pair and face lists left empty for attribute_folds(si, ...) to fill.
AttributionInput attribution_input(const MetricInput& in);

/// \throw InvalidInput for missing lists or settings out of range.
FoldAttribution attribute_folds(const AttributionInput& in, const AttributionSettings& settings = {});

/// attribute_folds with the lists filled in: the new and rest pairs of `si` (computed with keep_pairs)
/// and the flipped faces of evaluate_surface_distortion(*in.rest, *in.deformed). The list pointers of
/// `in` are ignored. \throw InvalidInput when `si` was computed without keep_pairs or is unavailable.
FoldAttribution attribute_folds(const SelfIntersectionMetrics& si, AttributionInput in,
                                const AttributionSettings& settings = {});

/// The metric keys: attribution_pairs, attribution_flipped (counts by cause and total; flipped faces
/// have no collision or piecewise cause),
/// attribution_pairs_by_regions, attribution_list, attribution_chord_epsilon, attribution_chord_null_reason.
nlohmann::json attribution_json(const FoldAttribution& a, const AttributionSettings& settings);

/// The deformed mesh split per face (as intersection_highlight_mesh) coloured by cause: collision red
/// (230,30,30), piecewise dark red (140,20,60), discretisation blue (40,90,230), rest_adjacent orange (240,160,20), other magenta
/// (200,40,200) for faces of new pairs and flipped faces (the first cause in that order wins); faces
/// intersecting at rest only yellow (235,215,110); others light grey (200,200,200).
ColoredMesh attribution_highlight_mesh(const Faces& F, const Positions& deformed, const FoldAttribution& a,
                                       const std::vector<FacePair>& rest_pairs);

/// The fold criterion of vfsd-refined (deform/refinement.h FoldFinder, RefineSettings::fold_rounds): the
/// faces of the deformed mesh's new self-intersecting pairs (counted through `face_origin`, the unrefined
/// face of every face, as evaluate_self_intersections counts them; at most 100,000 pairs) whose two faces
/// both move with the flow. A face with every corner in H ∪ I moves rigidly and one with every corner in
/// O ∪ Fx stays, so splitting cannot change them: such pairs are the piecewise scheme's or collisions.
/// Each such pair gives f then g. Empty when the mesh is not a CGAL surface (non-manifold).
std::vector<int> refinable_fold_faces(const Mesh& rest, const Positions& deformed, const std::vector<int>& face_origin,
                                      const std::vector<Region>& labels);

}  // namespace vfsd
