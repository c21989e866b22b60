#include "optimize/validity_repair.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "bezier/jacobian_determinant.hpp"
#include "report/quality.hpp"

namespace codt::optimize {
namespace {

// Moves the control points of element e whose rank is at most max_rank (every point when there are
// no ranks) by `t` toward their straight positions between the reference corners; returns whether any
// point moved.
bool straighten(mesh::BezierMesh& mesh, const std::vector<double>& reference, const bezier::MultiIndexSet& set, int e, double t,
                const std::vector<char>* rank = nullptr, int max_rank = 0) {
  const int d = mesh.dim, n = mesh.order, nctrl = set.size();
  const int* row = &mesh.elements[static_cast<size_t>(e) * nctrl];
  bool moved = false;
  for (int a = 0; a < nctrl; ++a) {
    if (rank && (*rank)[row[a]] > max_rank) continue;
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

// Per control point, the elements that hold it.
std::vector<std::vector<int>> elements_of_control_points(const mesh::BezierMesh& mesh) {
  const int nctrl = bezier::MultiIndexSet(mesh.dim, mesh.order).size();
  std::vector<std::vector<int>> out(mesh.num_control_points());
  for (int e = 0; e < mesh.num_elements(); ++e)
    for (int a = 0; a < nctrl; ++a) out[mesh.elements[static_cast<size_t>(e) * nctrl + a]].push_back(e);
  return out;
}

}  // namespace

RepairStats repair_invalid_elements(mesh::BezierMesh& mesh, const std::vector<double>& reference, const std::vector<char>* rank) {
  RepairStats stats;
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  const int nctrl = set.size(), d = mesh.dim;
  const int top_rank = rank ? *std::max_element(rank->begin(), rank->end()) : 0;
  const std::vector<std::vector<int>> elements_of = elements_of_control_points(mesh);
  std::vector<bezier::JacobianSign> signs = report::certify(mesh).signs;
  std::map<int, int> bad;  // element -> attempts made on it
  for (int e = 0; e < mesh.num_elements(); ++e)
    if (signs[e] != bezier::JacobianSign::certified_valid) bad.emplace(e, 0);
  std::set<int> touched;
  // Attempt 0 straightens the rank-0 points all the way; then, rank by rank, four attempts move the
  // points up to that rank a quarter of the way each; past the top rank, every point goes all the way.
  constexpr int per_rank = 4;
  for (; !bad.empty() && stats.passes < 100; ++stats.passes) {  // each move contracts toward straight
    std::set<int> affected;
    for (auto& [e, attempts] : bad) {
      touched.insert(e);
      const int k = attempts++;
      const int max_rank = k == 0 ? 0 : (k - 1) / per_rank + 1;
      const double t = k == 0 || max_rank > top_rank ? 1.0 : 0.25;
      if (!straighten(mesh, reference, set, e, t, rank, std::min(max_rank, top_rank))) continue;
      for (int a = 0; a < nctrl; ++a) {
        const std::vector<int>& around = elements_of[mesh.elements[static_cast<size_t>(e) * nctrl + a]];
        affected.insert(around.begin(), around.end());
      }
    }
    const bool exhausted = std::all_of(bad.begin(), bad.end(), [&](const auto& b) { return b.second > top_rank * per_rank + 1; });
    if (affected.empty() && exhausted) break;  // every point of every element left is straight
    for (int e : affected) {
      std::vector<double> ctrl(static_cast<size_t>(nctrl) * d);
      for (int a = 0; a < nctrl; ++a) std::copy_n(&mesh.control_points[mesh.elements[static_cast<size_t>(e) * nctrl + a] * d], d, &ctrl[a * d]);
      signs[e] = bezier::classify_jacobian(set, ctrl.data());
      if (signs[e] == bezier::JacobianSign::certified_valid) bad.erase(e);
      else bad.emplace(e, 0);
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
  const std::vector<std::vector<int>> elements_of = elements_of_control_points(mesh);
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
      straighten(mesh, reference, set, e, 0.5, &fixed, 0);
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
