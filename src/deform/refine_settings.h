#pragma once
/// \file refine_settings.h
/// Settings and report of the flow-adaptive refinement (deform/refinement.h, docs/method.md
/// "Flow-adaptive refinement"); kept apart so Problem and Deformer can carry them without the algorithm.

#include <string>
#include <vector>

namespace vfsd {

struct RefineSettings {
  /// Chord deviation |φ(m) − ½(φ(a) + φ(b))| of an edge (m its rest midpoint) above which the edge is split,
  /// relative to the bounding-box diagonal. Default 1e-3 (scenario "refine.epsilon", `--refine EPS`).
  double epsilon = 1e-3;
  /// Vertex budget: refinement stops before the mesh exceeds this many vertices; 0 (default) = 8 × the
  /// original count (scenario "refine.max_vertices", `--max-vertices`).
  long long max_vertices = 0;
  /// Also split an edge whose chord deviation exceeds this fraction of its deformed length (the edge
  /// bends by more than ~45° at 0.1), once the deviation exceeds 100 × the integration tolerance; 0 = off.
  /// Default 0.1 (scenario "refine.relative").
  double relative = 0.1;
  /// Also split the candidate edges at a vertex whose Jacobian normal (deform/jacobian_normals.h) and mesh
  /// normal differ by more than this angle, and the edges of a face whose deformed normal differs by more
  /// from its rest normal carried by the mean F of its corners, in degrees; 0 = off. Default 20 (scenario
  /// "refine.normal_angle_deg").
  double normal_angle_deg = 20.0;
  /// Noise floor of the relative and normal criteria: an edge whose deformed length is below this many times the measured integration error (RefineReport::integration_noise) is
  /// not split by them. Below that size the mapped vertices' own errors turn chords and normals, so those
  /// criteria would split on noise, and the tiny faces flip (docs/method.md "Flow-adaptive refinement").
  /// The chord criterion is not floored (ε × diagonal is far above the noise). 0 = no floor. Default 20
  /// (scenario "refine.noise_factor").
  double noise_factor = 20.0;
  /// Longest-edge bisection ranks a face's edges by their deformed length (true) or their rest length.
  /// Where the flow squeezes the surface in one direction and stretches it in the other, rest-shaped
  /// faces become deformed slivers as thin as the integration noise, whatever the refinement depth, and
  /// flip; cut along the deformed length, faces become well shaped where it matters, the deformed mesh
  /// (docs/method.md "Flow-adaptive refinement"). Default true (scenario "refine.split_deformed").
  bool split_deformed = true;
  /// Coherent integration (docs/method.md "Flow-adaptive refinement", item 10). DOPRI5 gives every path
  /// line its own step sequence, so neighbouring vertices carry independent errors, and a refinement that
  /// reaches faces as small as that noise stops at the noise floor (stop reason "noise_floor") with faces
  /// whose orientation the noise decides. Such a refinement is run again with RK4 at one step sequence for
  /// every path line: its errors are correlated between neighbours, the discrete map is smooth at every
  /// scale, the floor is 0, and the refined problem integrates with that RK4 from then on.
  /// -1 (default): the smallest step count of {25, 50, 100, 200, 400} whose error on the noise sample is at
  /// most the adaptive run's; none is: no re-run (a fixed step sequence would be less accurate than DOPRI5
  /// there). 0: never (keep the floor's result); N >= 1: N steps, whatever their error.
  /// Only for problems that integrate with DOPRI5 (scenario "refine.coherent_steps").
  int coherent_steps = -1;
  /// Fold criterion (docs/method.md "Flow-adaptive refinement", item 11): when no other criterion marks an
  /// edge, the refinement asks its fold finder (refinement.h; the vfsd-refined method passes CGAL's
  /// self-intersections) for the faces of the deformed mesh's new self-intersecting pairs whose two faces
  /// both move with the flow (not all-rigid, not all-static), and splits their candidate edges: a crossing
  /// of two sheets closer than their chord deviation. At most this many such rounds; 0 = off. Default 8
  /// (scenario "refine.fold_rounds"). Without a finder (refine_problem's default) the criterion is off.
  int fold_rounds = 8;
  /// Edges shorter than this fraction of the diagonal at rest are never split. Default 1e-6.
  double min_edge = 1e-6;
  /// At most this many rounds. Default 40.
  int max_rounds = 40;

  /// \throw InvalidInput naming the field for a non-finite or out-of-range value.
  void validate() const;
};

/// One round of refinement: the edges that exceeded a criterion and the vertices the split added.
struct RefineRound {
  long long evaluated = 0;       ///< edges whose midpoint was mapped this round (new candidate edges)
  double max_deviation = 0.0;    ///< largest chord deviation over all candidate edges, × 1/diagonal
  long long marked_chord = 0;    ///< edges over epsilon
  long long marked_relative = 0; ///< further edges over the relative criterion
  long long marked_normal = 0;   ///< further edges at vertices over the normal angle
  double normal_angle_max_deg = 0.0;  ///< largest Jacobian-vs-mesh normal angle this round
  long long faces_over_angle = 0;     ///< faces whose normal is farther than normal_angle_deg from cof(F̄) n
  long long added = 0;           ///< vertices added by the split (marked edges and their closure)
  long long unsplittable = 0;    ///< edges found unsplittable this round (midpoint not integrable)
  long long blocked = 0;         ///< marked edges left unsplit because splitting them needs an unsplittable edge
  long long floored = 0;         ///< edges over the relative or normal criterion left unsplit: shorter than the noise floor
  long long marked_fold = 0;     ///< edges of faces in new self-intersecting pairs (fold criterion; other criteria marked none)
};

struct RefineReport {
  RefineSettings settings;            ///< as run (max_vertices resolved)
  long long vertices_before = 0, vertices_after = 0;
  long long faces_before = 0, faces_after = 0;
  std::vector<RefineRound> rounds;    ///< the last round evaluates and adds nothing unless the budget stopped it
  double epsilon_reached = 0.0;       ///< the largest chord deviation left, × 1/diagonal
  double normal_angle_p95_deg = 0.0;  ///< Jacobian-vs-mesh normal angle left (0 when the criterion is off)
  double normal_angle_max_deg = 0.0;
  /// "converged" (no edge over a criterion), "budget" (max_vertices), "rounds" (max_rounds),
  /// "min_edge" (only edges shorter than min_edge exceed a criterion), "noise_floor" (only edges below the
  /// noise floor exceed the relative or normal criterion) or "unsplittable" (only edges that are
  /// unsplittable, or whose split needs one by the longest-edge rule, exceed a criterion).
  std::string stop_reason;
  /// Edges whose rest midpoint's path line cannot be integrated at the problem's integration settings
  /// (DOPRI5 step below h_min, too many steps, non-finite) or ends inside a tube: never split (a new
  /// vertex there would fail every deformation of the refined mesh), counted here, not a failure.
  long long unsplittable_edges = 0;
  std::string unsplittable_reason;    ///< the first such failure ("" when none)
  long long blocked_edges = 0;        ///< marked edges left unsplit because of them, all rounds
  /// Vertices whose deformation gradient F (normal criterion) failed at the settings and was retried
  /// with a lower step floor (deformation_gradients_or_fail), and those that failed the retry too: the
  /// normal criterion skips them (and their faces); they are still deformed like any vertex.
  long long gradient_retried = 0, gradient_failed = 0;
  std::string gradient_reason;        ///< the first retry failure ("" when none)
  /// The integration error of the λ = 1 map, measured before the first round: the largest distance between
  /// the deformed position of up to 256 support vertices (evenly by index) and their path lines integrated
  /// again at atol / 100, × 1/diagonal. 0 without support vertices.
  double integration_noise = 0.0;
  double noise_floor = 0.0;           ///< noise_factor × integration_noise (× diagonal), the floor applied
  long long floored_edges = 0;        ///< RefineRound::floored of the last round
  /// Fold criterion: the rounds it marked edges in, and the faces the finder reported at its last call
  /// (those of new pairs whose faces both move with the flow; -1 when it was never called).
  int fold_rounds_run = 0;
  long long fold_faces_left = -1;
  /// The coherent re-run (RefineSettings::coherent_steps), when it ran: the RK4 step count the refined
  /// problem integrates with (0: the problem's own integrator was kept), that RK4's error on the noise
  /// sample (× 1/diagonal, against the same atol / 100 reference as integration_noise; when auto found no
  /// candidate accurate enough, coherent_rk4_steps is 0 and this is the 400-step error), and the adaptive
  /// refinement it replaced (its vertices, floored edges and time; its integration_noise is kept above).
  int coherent_rk4_steps = 0;
  double coherent_error = 0.0;
  long long adaptive_vertices = 0, adaptive_floored_edges = 0;
  double adaptive_ms = 0.0;
  long long path_lines = 0;           ///< path lines integrated: support midpoints (others are closed form) and the noise sample
  double ms = 0.0;                    ///< wall time of the refinement (λ = 1 deformation included; both runs when coherent)
};

}  // namespace vfsd
