#pragma once
/// \file static_contact.h
/// Collisions between the moving and the static part along the motion (docs/method.md §6.14, the paper's
/// future work "the finger tip through the thumb"). The piecewise scheme keeps O ∪ Fx still while H, I and
/// S travel through space, so a bent finger can pass through a static thumb although the continuous flow
/// is a diffeomorphism. The moving faces (a vertex in H ∪ I ∪ S) are tested against the static faces (all
/// three vertices in O ∪ Fx) with a CGAL AABB tree built once on the static part (it never moves), with
/// exact EPICK triangle–triangle predicates.
///
/// What counts as a contact: a (moving, static) pair that intersects and is not excluded. Excluded are
/// pairs that share a vertex (the support's outer rim and the outer band share vertices, so those pairs
/// touch at every amount) and pairs that already intersect at rest (a rest mesh that touches itself near
/// the band). Degenerate faces (collinear corners) are skipped. Every other intersection is new.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "deform/regions.h"
#include "mesh/mesh.h"

namespace vfsd {

struct ContactSettings {
  /// Spacing of the time samples as a fraction of the searched amount: λ = s·amount for s on the grid
  /// 0, step, 2·step, …, 1. Default 1/32. A part thinner than the motion of one step can be crossed
  /// between two samples unseen.
  double step = 1.0 / 32.0;
  /// Halvings of the interval between the last clean sample and the first contact. Default 12
  /// (λ* to 2⁻¹² of a step).
  int bisections = 12;
  /// `vfsd deform --stop-at-contact` deforms to (s_safe − margin)·amount, s_safe the last clean fraction
  /// below the contact. Default 0.01 (1% of the requested amount).
  double margin = 0.01;
  /// \throw InvalidInput naming the field for step ∉ (0, 1], bisections ∉ [0, 60], margin ∉ [0, 1).
  void validate() const;
};

/// One (moving, static) pair that intersects.
struct ContactPair {
  int moving_face = -1;
  int static_face = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< a point of the intersection (deformed space)
};

/// The AABB tree of the static faces and the pairs excluded at rest. Built once per problem; const
/// queries are thread-safe.
class StaticContactChecker {
 public:
  /// \throw InvalidInput when the labels do not match the mesh.
  StaticContactChecker(const Mesh& rest, const Regions& regions);
  ~StaticContactChecker();
  StaticContactChecker(const StaticContactChecker&) = delete;
  StaticContactChecker& operator=(const StaticContactChecker&) = delete;

  /// The new contacts at `positions` (#V×3, rest vertex order; static vertices are taken from the rest
  /// mesh, as every method keeps them there), sorted by (moving, static) face.
  /// \param max_pairs stop after this many (0: all). \pre positions.rows() == #V, finite.
  std::vector<ContactPair> contacts(const Positions& positions, std::size_t max_pairs = 0) const;

  int moving_faces() const;
  int static_faces() const;
  /// (moving, static) pairs without a shared vertex that intersect at rest (excluded).
  long long rest_contacts() const;
  /// "support", or "support+outer_band" for a face with vertices in several regions.
  std::string face_regions(int f) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The first contact along λ ∈ [0, amount].
struct ContactSearch {
  bool contact = false;       ///< a contact was found at some λ within [0, amount]
  double amount = 0.0;        ///< the amount searched
  double lambda_star = 0.0;   ///< first contact: the smallest λ found with a contact (bisected); else amount
  double lambda_safe = 0.0;   ///< the largest λ below lambda_star checked without contact; else amount
  ContactPair first;          ///< the lowest (moving, static) pair at lambda_star
  long long pairs = 0;        ///< contacts at lambda_star
  long long pairs_at_amount = 0;  ///< contacts at λ = amount
  int evaluations = 0;        ///< deformations evaluated (samples + bisections)
  double deform_ms = 0.0;     ///< time spent deforming at the samples
  double check_ms = 0.0;      ///< time spent in the AABB queries
};

/// Deformed positions at amount λ (the method under test; e.g. Deformer::deform(λ).positions).
using PositionsAt = std::function<Positions(double amount)>;

/// Samples λ = s·amount on the ContactSettings::step grid (s = 0 is the rest, skipped), and bisects
/// between the last clean sample and the first one with a contact. Throws what `positions_at` throws.
/// \pre settings valid; amount finite.
ContactSearch search_first_contact(const StaticContactChecker& checker, const PositionsAt& positions_at, double amount,
                                   const ContactSettings& settings = {});

/// One line: "contact at amount 0.6302 (clean up to 0.6299): moving face 12 (support) meets static face 345
/// (fixed) at (x, y, z); 7 face pairs".
std::string describe_contact(const StaticContactChecker& checker, const ContactSearch& search);

/// The report's "contact" keys (docs/design.md): contact, amount_searched, lambda_star, lambda_safe,
/// point, faces, regions, pairs, pairs_at_amount, rest_contacts, evaluations, deform_ms, check_ms.
nlohmann::json contact_json(const StaticContactChecker& checker, const ContactSearch& search);

}  // namespace vfsd
