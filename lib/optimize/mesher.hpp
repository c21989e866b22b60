#pragma once
// The mesher: initial points, restricted proxy Delaunay, then for each stage rounds of geometry
// iterations (L-BFGS on E_CODT with boundary forces) and topology checks (Feng et al. 2018, Sec. 3.7).
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "domain/domain.hpp"
#include "io/schedule.hpp"
#include "mesh/bezier_mesh.hpp"
#include "mesh/proxy_delaunay.hpp"
#include "report/quality.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::optimize {

/// One row of the progress table.
struct RoundRecord {
  int stage = 0, order = 1, round = 0;
  double lambda = 0.0, energy = 0.0;
  double max_move = 0.0;  ///< largest control point move of the round, relative to the local size
  int topology_changes = 0;  ///< 1 when the connectivity was rebuilt after the round
  int vertices = 0, elements = 0, boundary_faces = 0;
  double mean_gap = 0.0;  ///< mean distance of the boundary samples to the domain (relative to h)
  double elapsed = 0.0;
};

/// How the last stage ended: vertices_lost where its topology updates dropped more than
/// max_stage_vertex_loss of the vertices it started with.
enum class Termination { converged, max_rounds, vertices_lost, cancelled };
std::string to_string(Termination t);

struct MeshResult {
  int dim = 3;
  std::vector<double> vertices;  ///< the proxy vertices (the mesh's first control points)
  mesh::RestrictedDelaunay proxy;
  mesh::BezierMesh mesh;         ///< the final Bézier mesh: element k is proxy simplex k
  int threads = 1;       ///< worker threads used
  double h_scale = 0.0;  ///< the sizing scale chosen for the vertex budget: h(x) = h_scale · shape(x)
  std::vector<double> energy_history, lambda_history;
  std::vector<RoundRecord> rounds;
  int topology_updates = 0;
  int repaired_elements = 0;  ///< curved elements pulled toward their proxies to be certified valid

  mesh::CompactionCounts compaction;  ///< over the whole run
  int stages_ended_by_vertex_loss = 0;  ///< stages ended early because their updates dropped too many vertices
  int initial_vertices = 0;     ///< vertices of the initial mesh
  int initial_refinements = 0;  ///< Delaunay refinements run to calibrate the initial mesh to the budget
  int initial_feature_vertices = 0;  ///< initial vertices on protected creases and corners
  int initial_unprotected_creases = 0;  ///< creases the initial refinement left unprotected (sampled far below h)
  int initial_protected_creases = 0;    ///< creases it protected (3D surfaces): those the feature fitting fits
  bool fitted_features = false;         ///< the run fitted sharp features (boundary.feature_fitting, and features to fit)
  bool mended = false;                  ///< its restrictions were mended where not a manifold (boundary.mend_manifold)
  bool initial_keeps_domain = true;  ///< the initial refinement's cells fill the domain and bound its topology
  std::string initial_surface_refinement;  ///< how Mesh_3 refined a surface input (init::to_string(SurfaceRefinementMode)); empty otherwise
  int perturbation_moves = 0, slivers_before_perturbation = 0, slivers_after_perturbation = 0;
  int two_face_splits = 0;  ///< tetrahedra with two or three boundary faces split (3D, curved last stage)
  int two_face_flips = 0;   ///< and flipped apart, without a vertex
  int flat_caps_removed = 0;  ///< flat caps removed, their fourth face taking their place (3D, curved last stage)
  int flat_two_face_removed = 0;  ///< flat slivers with two boundary faces that the flips and splits left, removed: their inner faces take their place
  int returned_to_features = 0;  ///< vertices put back on their creases and corners at the last stage's end (boundary.return_to_features)
  int kept_off_domain = 0;       ///< boundary vertices left where they were at the last stage's end: on the domain, a tetrahedron of theirs turned over
  int short_edge_collapses = 0;  ///< vertices merged into the other end of a sliver's short edge (3D, curved last stage)
  int boundary_insertions = 0;  ///< vertices inserted where the curved boundary ended farthest (3D surfaces, curved last stage)
  int sliver_flips = 0, sliver_smoothing_moves = 0;  ///< after the last stage's perturbation (3D)
  Termination termination = Termination::max_rounds;
  double initial_s = 0.0, optimize_s = 0.0;  ///< timings (initial: refinement and first restriction)
  double iteration_s = 0.0;                  ///< mean time of one geometry iteration
  std::vector<double> stage_iteration_s;     ///< the same, per stage
};

/// The elements of a curved mesh not certified valid (invalid or uncertain; report::certify).
int uncertified_elements(const mesh::BezierMesh& mesh);

/// The two-sided Hausdorff distance of the mesh's boundary faces to the domain, per face too, with the
/// report's lattice and sample counts and `seed`, the domain's side on random samples: the insertion
/// rounds and the adaptation's rule choose by it. The report's facet lattice (report::DomainSampling)
/// finds the farthest corners better, but a run's choices made on it move the kept run at random:
/// elephant at 1000 vertices 0.2677 -> 0.3307 % by the report (with an edge on four faces), bunny00
/// 0.1824 -> 0.2945 %. Only the run written, once all are made, is chosen on it (run_adapted_mesher).
report::Hausdorff boundary_distances(const domain::Domain& domain, const mesh::BezierMesh& mesh, const mesh::RestrictedDelaunay& proxy, unsigned seed);

/// Runs the whole schedule. `shape` is the sizing field's shape (null: uniform); `on_round` is called
/// after every round; `cancel` (may be null) stops the run between iterations.
MeshResult run_mesher(const domain::Domain& domain, const sizing::SizingField* shape, const io::Schedule& schedule,
                      const std::function<void(const RoundRecord&)>& on_round, const std::atomic<bool>* cancel);

}  // namespace codt::optimize
