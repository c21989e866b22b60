#include "optimize/sliver_perturbation.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "report/quality.hpp"

namespace codt::optimize {
namespace {

// Angle quality of every active simplex: min(θ_min, 0.64 (180° - θ_max)), so that both slivers (small
// and large dihedral angles) and caps (one large angle) count as bad; q >= 25 means θ_min >= 25° and
// θ_max <= 140.9°.
std::vector<double> min_angles(const std::vector<double>& x, const mesh::RestrictedDelaunay& proxy) {
  std::vector<double> out;
  const int n = static_cast<int>(proxy.simplices.size()) / 4;
  for (int s = 0; s < n; ++s) {
    const std::vector<int> one(proxy.simplices.begin() + 4 * s, proxy.simplices.begin() + 4 * s + 4);
    const report::ProxyQuality q = report::proxy_quality(3, x, one);
    out.push_back(std::min(q.min_angle_deg, 0.64 * (180.0 - q.max_angle_deg)));
  }
  return out;
}

// The worst angle among the simplices that touch any of the given vertices.
double worst_around(const std::vector<double>& angles, const mesh::RestrictedDelaunay& proxy, const std::set<int>& vertices) {
  double worst = 180.0;
  for (size_t s = 0; s < angles.size(); ++s)
    for (int k = 0; k < 4; ++k)
      if (vertices.count(proxy.simplices[4 * s + k])) {
        worst = std::min(worst, angles[s]);
        break;
      }
  return worst;
}

// The worst angle quality of the restricted Delaunay simplices around v once v moves to `at`, computed
// on the vertices within two rings of v alone: v's Delaunay star only sees nearby vertices, so this
// screens a move cheaply before the whole triangulation is restricted again.
double worst_around_moved(const domain::Domain& domain, const std::vector<double>& x, const mesh::RestrictedDelaunay& proxy, int v,
                          const double* at, const mesh::RestrictionOptions& options, mesh::CircumcenterCache& cache) {
  std::set<int> ring{v};
  for (int step = 0; step < 2; ++step) {
    std::set<int> grown = ring;
    for (size_t s = 0; s < proxy.simplices.size(); s += 4)
      if (ring.count(proxy.simplices[s]) || ring.count(proxy.simplices[s + 1]) || ring.count(proxy.simplices[s + 2]) ||
          ring.count(proxy.simplices[s + 3]))
        grown.insert(proxy.simplices.begin() + s, proxy.simplices.begin() + s + 4);
    ring.swap(grown);
  }
  std::vector<double> points;
  int local_v = 0;
  for (int u : ring) {
    if (u == v) local_v = static_cast<int>(points.size()) / 3;
    const double* p = u == v ? at : &x[u * 3];
    points.insert(points.end(), p, p + 3);
  }
  const mesh::RestrictedDelaunay local = mesh::restricted_delaunay(3, points, domain, options, &cache);
  return worst_around(min_angles(points, local), local, {local_v});
}

}  // namespace

PerturbationStats perturb_slivers(const domain::Domain& domain, std::vector<double>& x, mesh::RestrictedDelaunay& proxy,
                                  const std::function<double(const double*)>& h, const PerturbationSettings& settings) {
  PerturbationStats stats;
  if (domain.dimension() != 3) return stats;
  std::mt19937_64 rng(settings.seed);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> angles = min_angles(x, proxy);
  auto count_slivers = [&](const std::vector<double>& a) {
    return static_cast<int>(std::count_if(a.begin(), a.end(), [&](double v) { return v < settings.target_deg; }));
  };
  stats.slivers_before = count_slivers(angles);
  stats.min_angle_before = angles.empty() ? 0.0 : *std::min_element(angles.begin(), angles.end());
  const int nfaces = static_cast<int>(proxy.face_simplex.size());
  int tried = 0;
  mesh::CircumcenterCache tested;  // a trial changes only the simplices around the moved vertex
  const int budget = std::max(100, static_cast<int>(settings.budget * 1000.0 / std::max<size_t>(1, x.size() / 3)));
  for (int pass = 0; pass < settings.passes && tried < budget; ++pass) {
    std::vector<int> slivers;
    for (size_t s = 0; s < angles.size(); ++s)
      if (angles[s] < settings.target_deg) slivers.push_back(static_cast<int>(s));
    if (slivers.empty()) break;
    std::sort(slivers.begin(), slivers.end(), [&](int a, int b) { return angles[a] < angles[b]; });
    std::vector<std::array<int, 4>> targets;
    for (int s : slivers) targets.push_back({proxy.simplices[4 * s], proxy.simplices[4 * s + 1], proxy.simplices[4 * s + 2], proxy.simplices[4 * s + 3]});
    for (const auto& sliver : targets) {
      std::set<int> boundary(proxy.boundary_faces.begin(), proxy.boundary_faces.end());
      const std::set<int> around(sliver.begin(), sliver.end());
      double worst = worst_around(angles, proxy, around);
      if (worst >= settings.target_deg) continue;  // already fixed by an earlier move
      for (int trial = 0; trial < settings.trials && tried < budget; ++trial, ++tried) {
        const int v = sliver[trial % 4];
        const double scale = (boundary.count(v) ? 0.1 : 1.0) * settings.max_move * h(&x[v * 3]) * unit(rng);
        double dir[3] = {gauss(rng), gauss(rng), gauss(rng)};
        const double l = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        std::vector<double> moved = x;
        for (int r = 0; r < 3; ++r) moved[v * 3 + r] += scale * dir[r] / l;
        if (worst_around_moved(domain, x, proxy, v, &moved[v * 3], settings.restriction, tested) <= worst) continue;
        mesh::RestrictedDelaunay candidate = mesh::restricted_delaunay(3, moved, domain, settings.restriction, &tested);
        if (static_cast<int>(candidate.face_simplex.size()) != nfaces) continue;  // keep the boundary as it is
        std::set<int> used(candidate.simplices.begin(), candidate.simplices.end());
        if (used.size() != x.size() / 3) continue;  // no vertex may drop out of the mesh
        const std::vector<double> candidate_angles = min_angles(moved, candidate);
        const double candidate_worst = worst_around(candidate_angles, candidate, around);
        if (candidate_worst > worst && *std::min_element(candidate_angles.begin(), candidate_angles.end()) >=
                                           std::min(worst, *std::min_element(angles.begin(), angles.end()))) {
          x.swap(moved);
          proxy = std::move(candidate);
          angles = candidate_angles;
          worst = candidate_worst;
          ++stats.moves;
          if (worst >= settings.target_deg) break;
        }
      }
    }
  }
  stats.slivers_after = count_slivers(angles);
  stats.min_angle_after = angles.empty() ? 0.0 : *std::min_element(angles.begin(), angles.end());
  return stats;
}

}  // namespace codt::optimize
