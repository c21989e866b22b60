#include "optimize/validity_repair.hpp"

#include <algorithm>
#include <set>

#include "report/quality.hpp"

namespace codt::optimize {
namespace {

// Moves the non-corner control points of element e by `t` toward their straight lattice positions.
void straighten(mesh::BezierMesh& mesh, const bezier::MultiIndexSet& set, int e, double t) {
  const int d = mesh.dim, n = mesh.order, nctrl = set.size();
  const int* row = &mesh.elements[static_cast<size_t>(e) * nctrl];
  for (int a = 0; a < nctrl; ++a) {
    if (*std::max_element(set[a].begin(), set[a].begin() + d + 1) == n) continue;  // a corner
    for (int r = 0; r < d; ++r) {
      double straight = 0.0;
      for (int k = 0; k <= d; ++k) straight += static_cast<double>(set[a][k]) / n * mesh.control_points[row[set.corner(k)] * d + r];
      double& c = mesh.control_points[row[a] * d + r];
      c += t * (straight - c);
    }
  }
}

}  // namespace

RepairStats repair_invalid_elements(mesh::BezierMesh& mesh, int max_passes) {
  RepairStats stats;
  if (mesh.order == 1) return stats;  // straight proxies of the restricted Delaunay are positively oriented
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  std::set<int> touched;
  for (int pass = 0; pass <= max_passes; ++pass) {
    const report::Certificates c = report::certify(mesh);
    if (c.invalid == 0 && c.uncertain == 0) break;
    ++stats.passes;
    for (int e = 0; e < mesh.num_elements(); ++e)
      if (c.signs[e] != bezier::JacobianSign::certified_valid) {
        touched.insert(e);
        straighten(mesh, set, e, pass == max_passes ? 1.0 : 0.5);
      }
  }
  stats.elements = static_cast<int>(touched.size());
  return stats;
}

}  // namespace codt::optimize
