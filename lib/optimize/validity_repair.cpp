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
// no ranks), and that `only` marks (by their index in the element) when given, by `t` toward their
// targets; returns whether any point moved.
bool move_toward(mesh::BezierMesh& mesh, const std::vector<double>& target, int nctrl, int e, double t, const std::vector<char>* rank = nullptr,
                 int max_rank = 0, const std::vector<char>* only = nullptr) {
  const int d = mesh.dim;
  const int* row = &mesh.elements[static_cast<size_t>(e) * nctrl];
  bool moved = false;
  for (int a = 0; a < nctrl; ++a) {
    if ((rank && (*rank)[row[a]] > max_rank) || (only && !(*only)[a])) continue;
    for (int r = 0; r < d; ++r) {
      double& c = mesh.control_points[row[a] * d + r];
      const double goal = target[row[a] * d + r];
      const double next = t == 1.0 ? goal : c + t * (goal - c);
      moved = moved || next != c;
      c = next;
    }
  }
  return moved;
}

// The control points of element e (marked by their index in the element) on which its smallest
// Bernstein coefficient of det J depends. Each column of J is a degree-(n-1) polynomial whose
// coefficient at γ involves the points γ + e_j, and det J's coefficient at β sums products of column
// coefficients at γ's with γ <= β: so the points α with α - e_j <= β for some j.
std::vector<char> worst_coefficient_points(const mesh::BezierMesh& mesh, const bezier::MultiIndexSet& set, int e) {
  const int d = mesh.dim, nctrl = set.size();
  const std::vector<double> c = bezier::jacobian_determinant_coefficients(set, mesh::element_control_points(mesh, e).data());
  const bezier::MultiIndex beta = bezier::MultiIndexSet(d, d * (mesh.order - 1))[static_cast<int>(std::min_element(c.begin(), c.end()) - c.begin())];
  std::vector<char> out(nctrl, 0);
  for (int a = 0; a < nctrl; ++a)
    for (int j = 0; j <= d && !out[a]; ++j) {
      if (set[a][j] == 0) continue;
      bool below = true;
      for (int k = 0; k <= d; ++k) below = below && set[a][k] - (k == j) <= beta[k];
      out[a] = below;
    }
  return out;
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
  const int nctrl = set.size();
  const int top_rank = rank ? *std::max_element(rank->begin(), rank->end()) : 0;
  const std::vector<std::vector<int>> elements_of = elements_of_control_points(mesh);
  std::vector<bezier::JacobianSign> signs = report::certify(mesh).signs;
  const std::vector<double> straight = mesh::lattice_positions(mesh, reference);
  std::map<int, int> bad;  // element -> attempts made on it
  for (int e = 0; e < mesh.num_elements(); ++e)
    if (signs[e] != bezier::JacobianSign::certified_valid) bad.emplace(e, 0);
  std::set<int> touched;
  // Attempt 0 moves the rank-0 points straight. Then, rank by rank, up to eight attempts move an eighth
  // of the way to straight the points of at most that rank on which the smallest Bernstein coefficient
  // of det J depends, then up to eight more every point of at most that rank (a step that moves nothing
  // is skipped). Past the top rank, every point goes straight.
  constexpr int per_step = 8, per_rank = 2 * per_step;
  const int last = top_rank * per_rank + 1;
  for (; !bad.empty() && stats.passes < 200; ++stats.passes) {  // each move contracts toward straight
    std::set<int> affected;
    for (auto& [e, attempts] : bad) {
      touched.insert(e);
      if (affected.count(e)) continue;  // a point of it moved in this pass: certified again first
      const std::vector<char> culprits = worst_coefficient_points(mesh, set, e);
      bool moved = false;
      while (!moved && attempts <= last) {
        const int k = attempts++;
        const int max_rank = k == 0 ? 0 : (k - 1) / per_rank + 1;
        const bool targeted = k > 0 && (k - 1) % per_rank < per_step;
        if (k == 0) moved = move_toward(mesh, straight, nctrl, e, 1.0, rank, 0);
        else if (k == last) moved = move_toward(mesh, straight, nctrl, e, 1.0);
        else moved = move_toward(mesh, straight, nctrl, e, 1.0 / per_step, rank, max_rank, targeted ? &culprits : nullptr);
        if (!moved && k > 0 && k < last) attempts = std::min(last, (k - 1) / per_step * per_step + per_step + 1);  // the next step
      }
      if (!moved) continue;
      for (int a = 0; a < nctrl; ++a) {
        const std::vector<int>& around = elements_of[mesh.elements[static_cast<size_t>(e) * nctrl + a]];
        affected.insert(around.begin(), around.end());
      }
    }
    if (affected.empty()) break;  // every element left is straight
    for (int e : affected) {
      signs[e] = bezier::classify_jacobian(set, mesh::element_control_points(mesh, e).data());
      if (signs[e] == bezier::JacobianSign::certified_valid) bad.erase(e);
      else bad.emplace(e, 0);
    }
  }
  stats.elements = static_cast<int>(touched.size());
  return stats;
}

int undo_where_uncertified(mesh::BezierMesh& mesh, const std::vector<double>& before, const std::vector<bezier::JacobianSign>& signs_before) {
  const int nctrl = bezier::MultiIndexSet(mesh.dim, mesh.order).size(), d = mesh.dim;
  std::set<int> undone;
  for (bool changed = true; changed;) {
    changed = false;
    const std::vector<bezier::JacobianSign> signs = report::certify(mesh).signs;
    for (int e = 0; e < mesh.num_elements(); ++e) {
      if (signs_before[e] != bezier::JacobianSign::certified_valid || signs[e] == bezier::JacobianSign::certified_valid) continue;
      undone.insert(e);
      for (int a = 0; a < nctrl; ++a) {
        const int id = mesh.elements[static_cast<size_t>(e) * nctrl + a];
        for (int r = 0; r < d; ++r) changed = changed || mesh.control_points[id * d + r] != before[id * d + r];
        std::copy_n(&before[id * d], d, &mesh.control_points[id * d]);
      }
    }
  }
  return static_cast<int>(undone.size());
}

int raise_worst_jacobians(mesh::BezierMesh& mesh, const std::vector<char>& fixed, double below, int passes) {
  if (mesh.order == 1 || below <= 0) return 0;
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  const int nctrl = set.size(), d = mesh.dim;
  const report::ScaledJacobianSampler sampler(mesh.dim, mesh.order);
  std::vector<double> sj = report::element_scaled_jacobians(mesh);
  const std::vector<std::vector<int>> elements_of = elements_of_control_points(mesh);
  const std::vector<double> straight = mesh::lattice_positions(mesh, mesh.control_points);  // the corners are vertices: fixed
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
      move_toward(mesh, straight, nctrl, e, 0.5, &fixed, 0);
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
