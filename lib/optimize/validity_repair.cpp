#include "optimize/validity_repair.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "report/quality.hpp"

namespace codt::optimize {
namespace {

// Moves the control points of element e (those not marked in `fixed`, when given) by `t` toward their
// straight positions between the reference corners; returns whether any point moved.
bool straighten(mesh::BezierMesh& mesh, const std::vector<double>& reference, const bezier::MultiIndexSet& set, int e, double t,
                const std::vector<char>* fixed = nullptr) {
  const int d = mesh.dim, n = mesh.order, nctrl = set.size();
  const int* row = &mesh.elements[static_cast<size_t>(e) * nctrl];
  bool moved = false;
  for (int a = 0; a < nctrl; ++a) {
    if (fixed && (*fixed)[row[a]]) continue;
    for (int r = 0; r < d; ++r) {
      double straight = 0.0;
      for (int k = 0; k <= d; ++k) straight += static_cast<double>(set[a][k]) / n * reference[row[set.corner(k)] * d + r];
      double& c = mesh.control_points[row[a] * d + r];
      const double target = t == 1.0 ? straight : c + t * (straight - c);
      moved = moved || target != c;
      c = target;
    }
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

int raise_worst_jacobians(mesh::BezierMesh& mesh, const std::vector<char>& fixed, double below, int passes) {
  if (mesh.order == 1 || below <= 0) return 0;
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  const int nctrl = set.size(), d = mesh.dim;
  const report::ScaledJacobianSampler sampler(mesh.dim, mesh.order);
  std::vector<double> sj = report::element_scaled_jacobians(mesh);
  std::vector<std::vector<int>> elements_of(mesh.num_control_points());
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int a = 0; a < nctrl; ++a) elements_of[mesh.elements[static_cast<size_t>(e) * nctrl + a]].push_back(e);
  const std::vector<double> reference = mesh.control_points;  // for the corners, which are vertices: fixed
  int kept = 0;
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<int> poor;
    for (int e = 0; e < mesh.num_elements(); ++e)
      if (sj[e] < below) poor.push_back(e);
    std::stable_sort(poor.begin(), poor.end(), [&](int a, int b) { return sj[a] < sj[b]; });
    for (int e : poor) {
      const int* row = &mesh.elements[static_cast<size_t>(e) * nctrl];
      std::set<int> affected;
      std::vector<double> saved;  // restored when the move does not help
      for (int a = 0; a < nctrl; ++a) {
        saved.insert(saved.end(), &mesh.control_points[row[a] * d], &mesh.control_points[row[a] * d] + d);
        if (!fixed[row[a]]) affected.insert(elements_of[row[a]].begin(), elements_of[row[a]].end());
      }
      if (affected.empty()) continue;
      double before = INFINITY, after = INFINITY;
      for (int f : affected) before = std::min(before, sj[f]);
      straighten(mesh, reference, set, e, 0.5, &fixed);
      std::vector<double> updated;
      for (int f : affected) updated.push_back(sampler(mesh, f)), after = std::min(after, updated.back());
      if (after > before) {
        size_t k = 0;
        for (int f : affected) sj[f] = updated[k++];
        ++kept;
      } else {
        for (int a = 0; a < nctrl; ++a) std::copy_n(&saved[a * d], d, &mesh.control_points[row[a] * d]);
      }
    }
  }
  return kept;
}

}  // namespace codt::optimize
