#pragma once
// The run report (DESIGN.md, "Report"): one JSON object with stable field names.
#include <nlohmann/json.hpp>
#include <string>

#include "domain/domain.hpp"
#include "io/mesh_writers.hpp"
#include "optimize/mesher.hpp"
#include "report/quality.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::report {

struct RunContext {
  std::string input;
  nlohmann::json schedule;  ///< the resolved schedule
  int threads = 1;
  unsigned seed = 1;
  std::string backend = "openmp";
};

struct Outcome {
  nlohmann::json report;
  io::MeshOutput mesh;     ///< what the writers write
  int invalid_elements = 0;
};

/// The report's "jacobian" object: minimum scaled Jacobian, certificate counts, the worst elements
/// (invalid, then uncertain, then lowest scaled Jacobian: id, centroid φ(barycenter), figures).
nlohmann::json jacobian_summary(const mesh::BezierMesh& mesh, const std::vector<double>& scaled, const Certificates& certificates);

/// The figures of any Bézier mesh (DESIGN.md's report fields): counts, certified validity, scaled
/// Jacobian and the worst elements, proxy quality, and with a domain the two-sided Hausdorff distance
/// of the curved boundary (domain samples drawn with `seed`). `density` multiplies the Hausdorff
/// sampling (lattice segments per face edge, and domain samples by density^(d-1)): to check that the
/// figure has converged. In 3D, `features` compares the creases at sharp_angle_deg with the mesh's.
struct Figures {
  nlohmann::json report;
  std::vector<double> scaled_jacobian;  ///< per element
  int invalid_elements = 0;
};
Figures mesh_figures(const mesh::BezierMesh& mesh, const mesh::MeshBoundary& boundary, const domain::Domain* domain, unsigned seed,
                     int density = 1, double sharp_angle_deg = 60.0);

/// Certifies every element (det J sign), measures proxy quality and the two-sided Hausdorff distance,
/// and assembles the report with the run's histories and timings.
Outcome assess(const domain::Domain& domain, const optimize::MeshResult& result, const sizing::SizingField* shape,
               const RunContext& context);

}  // namespace codt::report
