#include "optimize/validity_repair.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "bezier/jacobian_determinant.hpp"
#include "domain/domain.hpp"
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

// The least Bernstein coefficient of det J of element e over |det| of its straight corners (all
// coefficients positive certify it valid, Johnen et al. 2013).
double least_coefficient(const mesh::BezierMesh& mesh, const bezier::MultiIndexSet& set, int e, double scale) {
  const std::vector<double> c = bezier::jacobian_determinant_coefficients(set, mesh::element_control_points(mesh, e).data());
  return *std::min_element(c.begin(), c.end()) / scale;
}

// The least angle of the straight simplices on the corners (`corners`: mesh::corner_simplices) of the
// elements `around`: dihedral angles in 3D, angles in 2D.
double least_corner_angle(const mesh::BezierMesh& mesh, const std::vector<int>& corners, const std::vector<int>& around) {
  std::vector<int> simplices;
  for (int e : around) simplices.insert(simplices.end(), corners.begin() + e * (mesh.dim + 1), corners.begin() + (e + 1) * (mesh.dim + 1));
  return report::proxy_quality(mesh.dim, mesh.control_points, simplices).min_angle_deg;
}

// |det| of the straight simplex on element e's corners: the scale of its det J.
double straight_scale(const mesh::BezierMesh& mesh, const bezier::MultiIndexSet& set, int e) {
  const int d = mesh.dim, nctrl = set.size();
  const int* row = &mesh.elements[static_cast<size_t>(e) * nctrl];
  int corner[4] = {0, 0, 0, 0};  // the element's control points at its corners (exponent n at one vertex)
  for (int a = 0; a < nctrl; ++a)
    for (int k = 0; k <= d; ++k)
      if (set[a][k] == mesh.order) corner[k] = row[a];
  double m[3][3] = {};
  for (int k = 0; k < d; ++k)
    for (int r = 0; r < d; ++r) m[k][r] = mesh.control_points[corner[k + 1] * d + r] - mesh.control_points[corner[0] * d + r];
  const double det = d == 2 ? m[0][0] * m[1][1] - m[0][1] * m[1][0]
                            : m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                                  m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  return std::max(std::abs(det), std::numeric_limits<double>::min());
}

// Compass search on control point p: moves it along the axes, halving the step, while that raises the
// least scaled coefficient (least_coefficient) over the elements that hold it. With `slide`, each trial
// slides along that boundary instead: the moved point's closest boundary point plus p's offset from the
// boundary (a boundary node keeps its distance to the domain). Returns whether it moved.
bool untangle_point(mesh::BezierMesh& mesh, const bezier::MultiIndexSet& set, const std::vector<int>& around, const std::vector<double>& scale, int p,
                    const domain::Domain* slide) {
  const int d = mesh.dim;
  auto worst = [&] {
    double w = INFINITY;
    for (int e : around) w = std::min(w, least_coefficient(mesh, set, e, scale[e]));
    return w;
  };
  double step = INFINITY;
  for (int e : around) step = std::min(step, 0.1 * std::pow(scale[e], 1.0 / d));
  double* x = &mesh.control_points[p * d];
  double offset[3] = {0, 0, 0};
  if (slide) {
    const domain::Point on = slide->closest_point(x);
    for (int r = 0; r < d; ++r) offset[r] = x[r] - on[r];
  }
  double best = worst();
  bool moved = false;
  constexpr int moves_per_level = 100;  // a flat element's step is tiny: the walk stops
  for (int level = 0; level < 6; ++level, step *= 0.5) {
    bool improved = true;
    for (int walked = 0; improved && walked < moves_per_level; ++walked) {
      improved = false;
      for (int dir = 0; dir < 2 * d && !improved; ++dir) {
        double kept[3];
        std::copy_n(x, d, kept);
        x[dir / 2] += dir % 2 ? -step : step;
        if (slide) {
          const domain::Point on = slide->closest_point(x);
          for (int r = 0; r < d; ++r) x[r] = on[r] + offset[r];
        }
        const double w = worst();
        if (w > best) best = w, improved = moved = true;
        else std::copy_n(kept, d, x);
      }
      if (best > 0) return moved;  // every coefficient around p positive: certified
    }
  }
  return moved;
}

}  // namespace

int untangle_free_points(mesh::BezierMesh& mesh, const std::vector<char>& rank, const domain::Domain* domain, double angle_floor_deg,
                         int passes) {
  if (mesh.order == 1) return 0;
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  const int nctrl = set.size();
  const std::vector<std::vector<int>> elements_of = elements_of_control_points(mesh);
  std::vector<double> scale(mesh.num_elements());
  for (int e = 0; e < mesh.num_elements(); ++e) scale[e] = straight_scale(mesh, set, e);
  std::vector<bezier::JacobianSign> signs = report::certify(mesh).signs;
  const std::vector<int> corners = mesh::corner_simplices(mesh);
  std::vector<char> on_boundary(mesh.num_control_points(), 0);
  for (int v : mesh::mesh_boundary(mesh).faces) on_boundary[v] = 1;
  int moves = 0;
  // Sweep 0 moves the free points (rank 0) of the elements not certified; sweep 1, on a domain, slides
  // their boundary nodes (ranks between 0 and the vertices'); sweep 2 moves their inner vertices.
  for (int pass = 0; pass < passes; ++pass)
    for (int sweep = 0; sweep < 3; ++sweep) {
      if (sweep == 1 && !domain) continue;
      std::set<int> affected;
      for (int e = 0; e < mesh.num_elements(); ++e) {
        if (signs[e] == bezier::JacobianSign::certified_valid) continue;
        for (int a = 0; a < nctrl; ++a) {
          const int p = mesh.elements[static_cast<size_t>(e) * nctrl + a];
          const bool movable = sweep == 0   ? rank[p] == 0
                               : sweep == 1 ? rank[p] > 0 && rank[p] < mesh.dim
                                            : rank[p] == mesh.dim && !on_boundary[p];
          if (!movable) continue;
          const std::vector<int>& around = elements_of[p];
          const bool guarded = sweep == 2 && angle_floor_deg > 0;  // a corner: the straight elements' angles change
          const double floor = guarded ? std::min(angle_floor_deg, least_corner_angle(mesh, corners, around)) : 0.0;
          const std::vector<double> was(&mesh.control_points[p * mesh.dim], &mesh.control_points[(p + 1) * mesh.dim]);
          if (!untangle_point(mesh, set, around, scale, p, sweep == 1 ? domain : nullptr)) continue;
          if (guarded && least_corner_angle(mesh, corners, around) < floor) {  // the walk is taken back
            std::copy(was.begin(), was.end(), &mesh.control_points[p * mesh.dim]);
            continue;
          }
          ++moves;
          affected.insert(around.begin(), around.end());
        }
      }
      for (int e : affected) signs[e] = bezier::classify_jacobian(set, mesh::element_control_points(mesh, e).data());
    }
  return moves;
}

RepairStats repair_invalid_elements(mesh::BezierMesh& mesh, const std::vector<double>& reference, const std::vector<char>* rank) {
  RepairStats stats;
  const bezier::MultiIndexSet set(mesh.dim, mesh.order);
  const int nctrl = set.size();
  const int top_rank = rank ? *std::max_element(rank->begin(), rank->end()) : 0;
  const std::vector<std::vector<int>> elements_of = elements_of_control_points(mesh);
  std::vector<bezier::JacobianSign> signs = report::certify(mesh).signs;
  const std::vector<double> straight = mesh::lattice_positions(mesh, reference);
  // The elements not certified, and the attempts made on each: they persist when a neighbor's move makes
  // a certified element bad again, so every element only moves further toward straight and the repair ends.
  std::set<int> bad;
  std::vector<int> attempts_of(mesh.num_elements(), 0);
  for (int e = 0; e < mesh.num_elements(); ++e)
    if (signs[e] != bezier::JacobianSign::certified_valid) bad.insert(e);
  std::set<int> touched;
  // Attempt 0 moves the rank-0 points straight. Then, rank by rank, up to eight attempts move an eighth
  // of the way to straight the points of at most that rank on which the smallest Bernstein coefficient
  // of det J depends, then up to eight more every point of at most that rank (a step that moves nothing
  // is skipped). Past the top rank, every point goes straight.
  constexpr int per_step = 8, per_rank = 2 * per_step;
  const int last = top_rank * per_rank + 1;
  for (; !bad.empty(); ++stats.passes) {  // each move contracts toward straight
    std::set<int> affected;
    for (int e : bad) {
      int& attempts = attempts_of[e];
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
      else bad.insert(e);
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
