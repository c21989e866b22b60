#include "report/report.hpp"

#include <algorithm>
#include <chrono>
#include <set>

#include "bezier/jacobian_determinant.hpp"
#include "report/quality.hpp"

namespace codt::report {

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
  const ProxyQuality quality = proxy_quality(d, x, simplices);
  out.mesh.scaled_jacobian = quality.scaled_jacobian;
  // Certificates from the Bernstein coefficients of det J (Johnen et al. 2013); order 1 here.
  const bezier::MultiIndexSet set(d, 1);
  int valid = 0, invalid = 0, uncertain = 0;
  for (int s = 0; s < n; ++s) {
    double ctrl[12];
    for (int k = 0; k <= d; ++k)
      for (int r = 0; r < d; ++r) ctrl[k * d + r] = x[simplices[s * (d + 1) + k] * d + r];
    switch (bezier::classify_jacobian(set, ctrl)) {
      case bezier::JacobianSign::certified_valid: ++valid; break;
      case bezier::JacobianSign::invalid: ++invalid; break;
      default: ++uncertain;
    }
    double c[3] = {0, 0, 0}, g[3];
    for (int k = 0; k <= d; ++k)
      for (int r = 0; r < d; ++r) c[r] += ctrl[k * d + r] / (d + 1);
    out.mesh.sizing.push_back(shape ? result.h_scale * shape->value_and_gradient(c, g) : result.h_scale);
  }
  out.invalid_elements = invalid;
  const double diagonal = domain.bounding_box().diagonal();
  const int nfaces = static_cast<int>(result.proxy.face_simplex.size());
  const Hausdorff h = boundary_hausdorff(domain, x, result.proxy.boundary_faces, 8, std::max(20000, 40 * nfaces), context.seed + 7);
  std::set<int> boundary_vertices(result.proxy.boundary_faces.begin(), result.proxy.boundary_faces.end());
  nlohmann::json& r = out.report;
  r["vertices"] = x.size() / d;
  r["boundary_vertices"] = boundary_vertices.size();
  r["elements"] = n;
  r["boundary_faces"] = nfaces;
  r["order"] = 1;
  r["dimension"] = d;
  r["hausdorff"] = {{"two_sided_pct", 100 * h.two_sided() / diagonal},
                    {"mesh_to_domain_pct", 100 * h.mesh_to_domain / diagonal},
                    {"domain_to_mesh_pct", 100 * h.domain_to_mesh / diagonal},
                    {"mean_pct", 100 * h.mean / diagonal}};
  r["jacobian"] = {{"min_scaled", quality.min_scaled_jacobian},
                   {"certified_valid", invalid == 0 && uncertain == 0},
                   {"certified_elements", valid},
                   {"invalid_elements", invalid},
                   {"uncertain_elements", uncertain}};
  r["quality"] = {{d == 3 ? "min_dihedral_deg" : "min_angle_deg", quality.min_angle_deg},
                  {d == 3 ? "max_dihedral_deg" : "max_angle_deg", quality.max_angle_deg},
                  {"elements_below_20_deg", quality.below_20_deg}};
  r["energy"] = {{"final", result.energy_history.empty() ? 0.0 : result.energy_history.back()}, {"history", result.energy_history}};
  r["lambda"] = {{"history", result.lambda_history}};
  r["rounds"] = result.rounds.size();
  r["topology_updates"] = result.topology_updates;
  r["sliver_perturbation"] = {{"moves", result.perturbation_moves},
                              {"below_target_before", result.slivers_before_perturbation},
                              {"below_target_after", result.slivers_after_perturbation}};
  r["termination"] = optimize::to_string(result.termination);
  r["sizing_scale"] = result.h_scale;
  const double report_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r["timings"] = {{"initial_s", result.initial_s},
                  {"optimize_s", result.optimize_s},
                  {"iteration_s", result.iteration_s},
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
