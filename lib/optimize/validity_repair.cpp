#include "optimize/validity_repair.hpp"

#include <set>

#include "report/quality.hpp"

namespace codt::optimize {
namespace {

// Moves every control point of element e by `t` toward its straight position between the reference
// corners; returns whether any point moved.
bool straighten(mesh::BezierMesh& mesh, const std::vector<double>& reference, const bezier::MultiIndexSet& set, int e, double t) {
  const int d = mesh.dim, n = mesh.order, nctrl = set.size();
  const int* row = &mesh.elements[static_cast<size_t>(e) * nctrl];
  bool moved = false;
  for (int a = 0; a < nctrl; ++a)
    for (int r = 0; r < d; ++r) {
      double straight = 0.0;
      for (int k = 0; k <= d; ++k) straight += static_cast<double>(set[a][k]) / n * reference[row[set.corner(k)] * d + r];
      double& c = mesh.control_points[row[a] * d + r];
      const double target = t == 1.0 ? straight : c + t * (straight - c);
      moved = moved || target != c;
      c = target;
    }
  return moved;
}

}  // namespace

RepairStats repair_invalid_elements(mesh::BezierMesh& mesh, const std::vector<double>& reference, int halving_passes) {
  RepairStats stats;
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  std::set<int> touched;
  for (bool moved = true; moved; ++stats.passes) {
    const report::Certificates c = report::certify(mesh);
    if (c.invalid == 0 && c.uncertain == 0) break;
    moved = false;
    for (int e = 0; e < mesh.num_elements(); ++e)
      if (c.signs[e] != bezier::JacobianSign::certified_valid) {
        touched.insert(e);
        moved = straighten(mesh, reference, set, e, stats.passes < halving_passes ? 0.5 : 1.0) || moved;
      }
  }
  stats.elements = static_cast<int>(touched.size());
  return stats;
}

}  // namespace codt::optimize
