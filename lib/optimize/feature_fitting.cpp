#include "optimize/feature_fitting.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "domain/point_index.hpp"

namespace codt::optimize {
namespace {

using EdgeKey = std::pair<int, int>;


EdgeKey edge_key(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

// The boundary edges of the proxy (3D: the faces' edges; 2D: the faces), each with the simplex of the
// first boundary face on it.
std::map<EdgeKey, int> boundary_edges(const mesh::RestrictedDelaunay& proxy) {
  const int d = proxy.dim;
  std::map<EdgeKey, int> edges;
  for (size_t f = 0; f < proxy.face_simplex.size(); ++f) {
    const int* face = &proxy.boundary_faces[f * d];
    for (int m = 0; m < (d == 3 ? 3 : 1); ++m) edges.emplace(edge_key(face[m], face[(m + 1) % d]), proxy.face_simplex[f]);
  }
  return edges;
}

// Per vertex, the mean length of its boundary edges (0 off the boundary).
std::vector<double> boundary_spacing(const std::map<EdgeKey, int>& edges, const std::vector<double>& vertices, int d) {
  const size_t n = vertices.size() / d;
  std::vector<double> sum(n, 0.0), count(n, 0.0);
  for (const auto& [key, element] : edges) {
    const double l = domain::distance(&vertices[key.first * d], &vertices[key.second * d], d);
    sum[key.first] += l, sum[key.second] += l;
    ++count[key.first], ++count[key.second];
  }
  for (size_t v = 0; v < n; ++v) sum[v] = count[v] > 0 ? sum[v] / count[v] : 0.0;
  return sum;
}

// One sample of a curved edge: position, derivative along its parameter and cubature weight.
struct EdgeSample {
  double x[3] = {0, 0, 0};
  double tangent[3] = {0, 0, 0};
  double weight = 0.0;  ///< w_q |x'|
};

EdgeSample edge_sample(const FaceBasis& basis, const std::vector<double>& x, const std::vector<int>& ids, int q, int d) {
  EdgeSample s;
  for (int j = 0; j < basis.nctrl; ++j) {
    const double b = basis.value[q * basis.nctrl + j];
    const double* db = &basis.deriv[(q * basis.nctrl + j) * 2];
    for (int r = 0; r < d; ++r) {
      s.x[r] += b * x[ids[j] * d + r];
      s.tangent[r] += (db[1] - db[0]) * x[ids[j] * d + r];
    }
  }
  s.weight = basis.rule->weights[q] * std::sqrt(s.tangent[0] * s.tangent[0] + s.tangent[1] * s.tangent[1] + s.tangent[2] * s.tangent[2]);
  return s;
}

}  // namespace

RestrictedFeatures restrict_features(const domain::CreaseCurves& creases, const mesh::RestrictedDelaunay& proxy,
                                     const std::vector<double>& vertices) {
  RestrictedFeatures out;
  const int d = proxy.dim;
  if (creases.empty() || vertices.empty()) return out;
  const std::map<EdgeKey, int> edges = boundary_edges(proxy);
  const std::vector<double> spacing = boundary_spacing(edges, vertices, d);
  const domain::PointIndex index(vertices, d);
  // Edges: a change of nearest vertex between consecutive samples of a polyline.
  const int nsamples = creases.sample_count();
  std::vector<int> nearest(nsamples);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nsamples; ++k) nearest[k] = index.nearest(&creases.samples()[k * 3]);
  std::set<EdgeKey> seen;
  for (int k = 0; k + 1 < nsamples; ++k) {
    if (creases.polyline_of(k) != creases.polyline_of(k + 1) || nearest[k] == nearest[k + 1]) continue;
    const EdgeKey key = edge_key(nearest[k], nearest[k + 1]);
    const auto it = edges.find(key);
    if (it != edges.end() && seen.insert(key).second) out.edges.push_back({key.first, key.second, it->second});
  }
  // Corners: the boundary vertex whose cell holds each, the nearest corner where a cell holds several.
  std::map<int, std::pair<double, int>> corner_of;
  for (size_t c = 0; c < creases.corners().size(); ++c) {
    double far = 0.0;
    const int v = index.nearest(creases.corners()[c].data(), &far);
    if (spacing[v] <= 0.0) continue;
    const auto [it, fresh] = corner_of.emplace(v, std::pair(far, static_cast<int>(c)));
    if (!fresh && far < it->second.first) it->second = {far, static_cast<int>(c)};
  }
  for (const auto& [v, corner] : corner_of) out.corners.push_back({v, corner.second, spacing[v]});
  return out;
}

void add_feature_forces(const domain::CreaseCurves& creases, const RestrictedFeatures& features, const mesh::BezierMesh& mesh,
                        const std::vector<double>& x, const FaceBasis& edge_basis, double lambda, const sizing::SizingField* sizing,
                        std::vector<double>& force) {
  const int d = mesh.dim;
  const int nedges = static_cast<int>(features.edges.size()), nq = edge_basis.rule->size();
  std::vector<std::vector<int>> ids(nedges);
  std::vector<EdgeSample> samples(static_cast<size_t>(nedges) * nq);
  std::vector<domain::Point> gaps(samples.size());  // f_{τ→C} = Π_C(x) - x
#pragma omp parallel for schedule(static)
  for (int e = 0; e < nedges; ++e) {
    const int ends[2] = {features.edges[e].a, features.edges[e].b};
    ids[e] = mesh::subsimplex_control_points(mesh, features.edges[e].element, ends, 2);
    for (int q = 0; q < nq; ++q) {
      EdgeSample& s = samples[static_cast<size_t>(e) * nq + q];
      s = edge_sample(edge_basis, x, ids[e], q, d);
      const domain::Point c = creases.closest_point(s.x);
      for (int r = 0; r < 3; ++r) gaps[static_cast<size_t>(e) * nq + q][r] = c[r] - s.x[r];
    }
  }
  if (nedges > 0) {
    // f_{C→τ}: each crease sample pulls the edge sample nearest to it (Eq. 15 on the creases).
    std::vector<double> positions(samples.size() * 3);
    for (size_t i = 0; i < samples.size(); ++i) std::copy_n(samples[i].x, 3, &positions[i * 3]);
    const domain::PointIndex index(positions, 3);
    std::vector<int> nearest(creases.sample_count());
#pragma omp parallel for schedule(static)
    for (int k = 0; k < creases.sample_count(); ++k) nearest[k] = index.nearest(&creases.samples()[k * 3]);
    std::vector<double> centroid(positions.size(), 0.0);
    std::vector<int> count(samples.size(), 0);
    for (size_t k = 0; k < nearest.size(); ++k) {  // in sample order: deterministic
      ++count[nearest[k]];
      for (int r = 0; r < 3; ++r) centroid[nearest[k] * 3 + r] += creases.samples()[k * 3 + r];
    }
    for (int e = 0; e < nedges; ++e) {
      const double chord = domain::distance(&x[features.edges[e].a * d], &x[features.edges[e].b * d], d);
      const double scale = lambda * chord * chord;  // λ e² (Sec. 3.8)
      for (int q = 0; q < nq; ++q) {
        const size_t i = static_cast<size_t>(e) * nq + q;
        const EdgeSample& s = samples[i];
        double pull[3] = {0, 0, 0};
        if (count[i] > 0) {
          const double t2 = s.tangent[0] * s.tangent[0] + s.tangent[1] * s.tangent[1] + s.tangent[2] * s.tangent[2];
          double along = 0.0;
          for (int r = 0; r < 3; ++r) pull[r] = centroid[i * 3 + r] / count[i] - s.x[r], along += pull[r] * s.tangent[r];
          for (int r = 0; r < 3; ++r) pull[r] -= t2 > 0 ? along / t2 * s.tangent[r] : 0.0;  // across the edge only
        }
        const double weight = scale * s.weight * sizing_weight(d, s.x, sizing);
        for (int j = 0; j < edge_basis.nctrl; ++j) {
          if (ids[e][j] == features.edges[e].a || ids[e][j] == features.edges[e].b) continue;  // the ends: see above
          for (int r = 0; r < d; ++r) force[ids[e][j] * d + r] += edge_basis.value[q * edge_basis.nctrl + j] * weight * (gaps[i][r] + pull[r]);
        }
      }
    }
  }
  for (const RestrictedFeatures::Corner& c : features.corners) {
    const double* p = &x[c.vertex * d];
    const domain::Point& target = creases.corners()[c.corner];
    const double weight = lambda * std::pow(c.spacing, 3) * sizing_weight(d, p, sizing);  // λ s³ (Sec. 3.8)
    for (int r = 0; r < d; ++r) force[c.vertex * d + r] += weight * (target[r] - p[r]);
  }
}

std::vector<int> crease_control_points(const RestrictedFeatures& features, const mesh::BezierMesh& mesh) {
  std::vector<int> ids;
  for (const RestrictedFeatures::Edge& e : features.edges) {
    const int ends[2] = {e.a, e.b};
    const std::vector<int> edge = mesh::subsimplex_control_points(mesh, e.element, ends, 2);
    ids.insert(ids.end(), edge.begin(), edge.end());
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

}  // namespace codt::optimize
