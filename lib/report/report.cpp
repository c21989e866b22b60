#include "report/report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>

#include "bezier/bernstein.hpp"
#include "bezier/jacobian_determinant.hpp"
#include "mesh/simplex_faces.hpp"
#include "report/quality.hpp"

namespace codt::report {

nlohmann::json jacobian_summary(const mesh::BezierMesh& mesh, const std::vector<double>& scaled, const Certificates& certificates) {
  const int d = mesh.dim;
  // The worst elements: invalid first, then uncertain, then by scaled Jacobian.
  std::vector<int> order(mesh.num_elements());
  std::iota(order.begin(), order.end(), 0);
  auto rank = [&](int e) { return certificates.signs[e] == bezier::JacobianSign::invalid ? 0 : certificates.signs[e] == bezier::JacobianSign::uncertain ? 1 : 2; };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return std::make_pair(rank(a), scaled[a]) < std::make_pair(rank(b), scaled[b]); });
  const bezier::MultiIndexSet set(d, mesh.order);
  std::vector<double> center_weights(set.size());
  const double barycenter[4] = {1.0 / (d + 1), 1.0 / (d + 1), 1.0 / (d + 1), 1.0 / (d + 1)};
  bezier::bernstein_values(set, barycenter, center_weights.data());
  nlohmann::json worst = nlohmann::json::array();
  for (size_t k = 0; k < std::min<size_t>(10, order.size()); ++k) {
    const int e = order[k];
    std::vector<double> c(d, 0.0);
    for (int a = 0; a < set.size(); ++a)
      for (int r = 0; r < d; ++r) c[r] += center_weights[a] * mesh.control_points[mesh.elements[static_cast<size_t>(e) * set.size() + a] * d + r];
    worst.push_back({{"id", e}, {"centroid", c}, {"scaled_jacobian", scaled[e]}, {"certificate", to_string(certificates.signs[e])}});
  }
  return {{"min_scaled", scaled.empty() ? 1.0 : *std::min_element(scaled.begin(), scaled.end())},
          {"certified_valid", certificates.invalid == 0 && certificates.uncertain == 0},
          {"certified_elements", certificates.valid},
          {"invalid_elements", certificates.invalid},
          {"uncertain_elements", certificates.uncertain},
          {"worst_elements", worst}};
}

Figures mesh_figures(const mesh::BezierMesh& mesh, const mesh::MeshBoundary& boundary, const domain::Domain* domain, unsigned seed,
                     int density, double sharp_angle_deg) {
  const int d = mesh.dim;
  const std::vector<int> simplices = mesh::corner_simplices(mesh);
  const ProxyQuality quality = proxy_quality(d, mesh.control_points, simplices);
  Figures out;
  out.scaled_jacobian = element_scaled_jacobians(mesh);
  // Certificates from the Bernstein coefficients of det J (Johnen et al. 2013).
  const Certificates certificates = certify(mesh);
  out.invalid_elements = certificates.invalid;
  const int nfaces = static_cast<int>(boundary.face_element.size());
  std::set<int> vertices(simplices.begin(), simplices.end()), boundary_vertices(boundary.faces.begin(), boundary.faces.end());
  nlohmann::json& r = out.report;
  r["vertices"] = vertices.size();
  r["boundary_vertices"] = boundary_vertices.size();
  r["elements"] = mesh.num_elements();
  r["boundary_faces"] = nfaces;
  const mesh::SurfaceTopology topology = mesh::surface_topology(d, boundary.faces);
  const mesh::NonManifold non_manifold = mesh::non_manifold_places(d, boundary.faces);
  r["boundary_topology"] = {{"components", topology.components},
                            {"euler_characteristic", topology.euler},
                            {"non_manifold_edges", non_manifold.edges},
                            {"non_manifold_vertices", non_manifold.vertices}};
  r["order"] = mesh.order;
  r["dimension"] = d;
  if (domain) {
    const mesh::SurfaceTopology expected = mesh::surface_topology(d, domain->boundary_mesh().cells);
    r["domain_topology"] = {{"components", expected.components}, {"euler_characteristic", expected.euler}};
    r["topology_matches"] = topology == expected;
    const double diagonal = domain->bounding_box().diagonal();
    const Hausdorff h = reported_hausdorff(*domain, mesh, boundary.faces, boundary.face_element, seed, density);
    r["hausdorff"] = {{"two_sided_pct", 100 * h.two_sided() / diagonal},
                      {"mesh_to_domain_pct", 100 * h.mesh_to_domain / diagonal},
                      {"domain_to_mesh_pct", 100 * h.domain_to_mesh / diagonal},
                      {"mean_pct", 100 * h.mean / diagonal},
                      {"mesh_to_domain_at", std::vector<double>(h.mesh_to_domain_at.begin(), h.mesh_to_domain_at.begin() + d)},
                      {"domain_to_mesh_at", std::vector<double>(h.domain_to_mesh_at.begin(), h.domain_to_mesh_at.begin() + d)}};
    if (d == 3) {
      const CreaseFit c = crease_fit(*domain, mesh, boundary.faces, boundary.face_element, sharp_angle_deg, hausdorff_lattice(mesh.order));
      auto pct = [&](double v) { return std::isfinite(v) ? nlohmann::json(100 * v / diagonal) : nlohmann::json(nullptr); };
      r["features"] = {{"sharp_angle_deg", sharp_angle_deg},
                       {"creases", c.creases},
                       {"corners", c.corners},
                       {"mesh_crease_edges", c.mesh_crease_edges},
                       {"crease_hausdorff_pct", pct(std::max(c.crease_to_mesh, c.mesh_to_crease))},
                       {"crease_to_mesh_pct", pct(c.crease_to_mesh)},
                       {"mesh_to_crease_pct", pct(c.mesh_to_crease)}};
    }
  }
  r["jacobian"] = jacobian_summary(mesh, out.scaled_jacobian, certificates);
  r["quality"] = {{d == 3 ? "min_dihedral_deg" : "min_angle_deg", quality.min_angle_deg},
                  {d == 3 ? "max_dihedral_deg" : "max_angle_deg", quality.max_angle_deg},
                  {"elements_below_20_deg", quality.below_20_deg}};
  return out;
}

Outcome assess(const domain::Domain& domain, const optimize::MeshResult& result, const sizing::SizingField* shape,
               const RunContext& context) {
  const auto start = std::chrono::steady_clock::now();
  const int d = result.dim;
  const std::vector<double>& x = result.vertices;
  const std::vector<int>& simplices = result.proxy.simplices;
  const int n = static_cast<int>(simplices.size()) / (d + 1);
  Outcome out;
  out.mesh.dim = d;
  out.mesh.vertices = x;
  out.mesh.simplices = simplices;
  out.mesh.boundary_faces = result.proxy.boundary_faces;
  out.mesh.face_element = result.proxy.face_simplex;
  out.mesh.bezier = result.mesh;
  const Figures figures = mesh_figures(result.mesh, {result.proxy.boundary_faces, result.proxy.face_simplex}, &domain, context.seed + 7, 1,
                                       context.schedule["boundary"]["sharp_angle_deg"].get<double>());
  out.mesh.scaled_jacobian = figures.scaled_jacobian;
  out.invalid_elements = figures.invalid_elements;
  for (int s = 0; s < n; ++s) {
    double c[3] = {0, 0, 0}, g[3];
    for (int k = 0; k <= d; ++k)
      for (int r = 0; r < d; ++r) c[r] += x[simplices[s * (d + 1) + k] * d + r] / (d + 1);
    out.mesh.sizing.push_back(shape ? result.h_scale * shape->value_and_gradient(c, g) : result.h_scale);
  }
  nlohmann::json& r = out.report;
  r = figures.report;
  r["energy"] = {{"final", result.energy_history.empty() ? 0.0 : result.energy_history.back()}, {"history", result.energy_history}};
  r["lambda"] = {{"history", result.lambda_history}};
  r["rounds"] = result.rounds.size();
  r["topology_updates"] = result.topology_updates;
  r["sliver_perturbation"] = {{"moves", result.perturbation_moves},
                              {"below_target_before", result.slivers_before_perturbation},
                              {"below_target_after", result.slivers_after_perturbation}};
  r["sliver_flips"] = {{"flips", result.sliver_flips}, {"smoothing_moves", result.sliver_smoothing_moves}, {"two_face_splits", result.two_face_splits}, {"two_face_flips", result.two_face_flips}, {"flat_caps_removed", result.flat_caps_removed}, {"flat_two_face_removed", result.flat_two_face_removed}, {"short_edge_collapses", result.short_edge_collapses}, {"returned_to_features", result.returned_to_features}, {"kept_off_domain", result.kept_off_domain}};
  r["boundary_insertions"] = result.boundary_insertions;
  r["repaired_elements"] = result.repaired_elements;
  r["initial_mesh"] = {{"vertices", result.initial_vertices},
                       {"refinements", result.initial_refinements},
                       {"feature_vertices", result.initial_feature_vertices},
                       {"keeps_domain", result.initial_keeps_domain}};
  if (!result.initial_surface_refinement.empty()) {
    r["initial_mesh"]["surface_refinement"] = result.initial_surface_refinement;
    r["initial_mesh"]["unprotected_creases"] = result.initial_unprotected_creases;
    r["initial_mesh"]["protected_creases"] = result.initial_protected_creases;
  }
  if (r.contains("features")) r["features"]["fitted"] = result.fitted_features;
  r["compaction"] = {{"relocated_vertices", result.compaction.relocated},
                     {"dropped_vertices", result.compaction.dropped},
                     {"stages_ended", result.stages_ended_by_vertex_loss}};
  r["termination"] = optimize::to_string(result.termination);
  r["sizing_scale"] = result.h_scale;
  const double report_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r["timings"] = {{"initial_s", result.initial_s},
                  {"optimize_s", result.optimize_s},
                  {"iteration_s", result.iteration_s},
                  {"stage_iteration_s", result.stage_iteration_s},
                  {"report_s", report_s},
                  {"total_s", result.initial_s + result.optimize_s + report_s}};
  r["backend"] = context.backend;
  r["threads"] = context.threads;
  r["seed"] = context.seed;
  r["input"] = context.input;
  r["schedule"] = context.schedule;
  return out;
}

}  // namespace codt::report
