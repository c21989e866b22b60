#include "optimize/boundary_interpolation.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "bezier/bernstein.hpp"
#include "bezier/lagrange.hpp"
#include "bezier/multi_index.hpp"

namespace codt::optimize {
namespace {

// Where a face's Lagrange nodes go on the boundary.
enum class Placement {
  nearest,  ///< the closest boundary point of each optimized node: follows the optimized face
  spread,   ///< the closest boundary point of the straight lattice between the projected corners:
            ///< evenly spread nodes, as Gmsh places them
};

// How far a node may move onto a feature, times the edge's chord (or the corner vertex's spacing).
constexpr double feature_reach = 0.2;
// A vertex's move onto a crease may not leave one of its boundary faces with an angle under this (and
// under the face's least angle without the move).
constexpr double flat_face_deg = 10.0;

// The least angle of the triangle a b c, in degrees (0 when an edge has no length).
double least_angle_deg(const domain::Point& a, const domain::Point& b, const domain::Point& c) {
  const domain::Point* p[3] = {&a, &b, &c};
  double least = 180.0;
  for (int k = 0; k < 3; ++k) {
    const domain::Point &o = *p[k], &u = *p[(k + 1) % 3], &w = *p[(k + 2) % 3];
    const double du[3] = {u[0] - o[0], u[1] - o[1], u[2] - o[2]}, dw[3] = {w[0] - o[0], w[1] - o[1], w[2] - o[2]};
    const double lengths = std::hypot(du[0], du[1], du[2]) * std::hypot(dw[0], dw[1], dw[2]);
    if (!(lengths > 0)) return 0.0;
    const double cosine = std::clamp((du[0] * dw[0] + du[1] * dw[1] + du[2] * dw[2]) / lengths, -1.0, 1.0);
    least = std::min(least, std::acos(cosine) * 180.0 / M_PI);
  }
  return least;
}

// Where a boundary node goes: onto the creases when it lies on a restricted edge or is a vertex at the
// end of one, onto its corner when it is a restricted vertex (within feature_reach), else onto the
// closest boundary point. A vertex's move onto a crease that would flatten one of its boundary faces
// is refused: it goes onto the closest boundary point.
class NodePlacement {
 public:
  NodePlacement(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, const mesh::BezierMesh& mesh, const FeatureTargets& features)
      : domain_(domain) {
    if (!features.creases || !features.restricted) return;
    creases_ = features.creases;
    const int d = mesh.dim;
    const auto chord = [&](int a, int b) { return domain::distance(&mesh.control_points[a * d], &mesh.control_points[b * d], d); };
    for (const RestrictedFeatures::Edge& e : features.restricted->edges) {
      const double reach = feature_reach * chord(e.a, e.b);
      edge_reach_[{std::min(e.a, e.b), std::max(e.a, e.b)}] = reach;
      for (int v : {e.a, e.b}) {
        const auto [it, fresh] = vertex_reach_.emplace(v, reach);
        if (!fresh) it->second = std::min(it->second, reach);
      }
    }
    for (const RestrictedFeatures::Corner& c : features.restricted->corners)
      corner_[c.vertex] = {&features.creases->corners()[c.corner], feature_reach * c.spacing};
    if (mesh.dim == 3) refuse_flattening_moves(proxy, mesh);
  }

  // Where the node at x goes; `corners` are the face's vertices whose exponent in the node is not 0.
  domain::Point place(const double* x, const std::vector<int>& corners) const {
    if (creases_ && corners.size() == 1) {
      if (const auto c = corner_.find(corners[0]); c != corner_.end() && within(x, *c->second.first, c->second.second)) return *c->second.first;
      if (const auto v = vertex_reach_.find(corners[0]); v != vertex_reach_.end() && !refused_.count(corners[0])) return on_crease(x, v->second);
    }
    if (creases_ && corners.size() == 2)
      if (const auto e = edge_reach_.find({std::min(corners[0], corners[1]), std::max(corners[0], corners[1])}); e != edge_reach_.end())
        return on_crease(x, e->second);
    return domain_.closest_point(x);
  }

 private:
  bool within(const double* x, const domain::Point& p, double reach) const { return domain::distance(x, p.data(), domain_.dimension()) <= reach; }
  domain::Point on_crease(const double* x, double reach) const {
    const domain::Point c = creases_->closest_point(x);
    return within(x, c, reach) ? c : domain_.closest_point(x);
  }

  // Three vertices of a face moved onto one nearly straight crease leave it flat, and its tetrahedron
  // with it. Per boundary face, in order, while its least angle with its vertices placed is under
  // flat_face_deg and under what it is with them on their closest points, the move onto a crease whose
  // refusal leaves the largest least angle is refused (where that is larger).
  void refuse_flattening_moves(const mesh::RestrictedDelaunay& proxy, const mesh::BezierMesh& mesh) {
    for (size_t f = 0; f < proxy.face_simplex.size(); ++f) {
      const int* v = &proxy.boundary_faces[f * 3];
      const auto may_move = [&](int k) { return vertex_reach_.count(v[k]) && !corner_.count(v[k]); };  // onto a crease; not a corner's vertex
      if (!may_move(0) && !may_move(1) && !may_move(2)) continue;  // no closest-point queries for the faces away from the creases
      std::array<domain::Point, 3> placed, closest;
      for (int k = 0; k < 3; ++k) {
        placed[k] = place(&mesh.control_points[v[k] * 3], {v[k]});
        closest[k] = domain_.closest_point(&mesh.control_points[v[k] * 3]);
      }
      const double unmoved = least_angle_deg(closest[0], closest[1], closest[2]);
      for (double least = least_angle_deg(placed[0], placed[1], placed[2]); least < std::min(flat_face_deg, unmoved);) {
        int refused = -1;
        for (int k = 0; k < 3; ++k) {
          if (!may_move(k) || placed[k] == closest[k]) continue;
          std::array<domain::Point, 3> without = placed;
          without[k] = closest[k];
          const double angle = least_angle_deg(without[0], without[1], without[2]);
          if (angle > least) least = angle, refused = k;
        }
        if (refused < 0) break;
        refused_.insert(v[refused]);
        placed[refused] = closest[refused];
      }
    }
  }

  const domain::Domain& domain_;
  const domain::CreaseCurves* creases_ = nullptr;
  std::map<std::pair<int, int>, double> edge_reach_;
  std::map<int, double> vertex_reach_;
  std::map<int, std::pair<const domain::Point*, double>> corner_;
  std::set<int> refused_;  ///< vertices whose move onto a crease would flatten a face
};

// New control points of every boundary face (in face_control_points order) for one placement. Every
// face reads the mesh before any is written; a node on a shared edge depends on that edge only, so
// shared control points get one position.
std::vector<std::vector<double>> interpolating_faces(const domain::Domain& domain, const NodePlacement& onto, const mesh::RestrictedDelaunay& proxy,
                                                     const mesh::BezierMesh& mesh, const std::vector<std::vector<int>>& ids,
                                                     Placement placement) {
  const int d = mesh.dim, n = mesh.order;
  const bezier::MultiIndexSet face_set(d - 1, n);
  const int nfaces = static_cast<int>(ids.size());
  std::vector<std::vector<double>> ctrl(nfaces);
#pragma omp parallel for schedule(static)
  for (int f = 0; f < nfaces; ++f) {
    std::vector<double> nodes(ids[f].size() * d);
    if (placement == Placement::nearest) {
      std::vector<double> c(ids[f].size() * d);
      for (size_t j = 0; j < ids[f].size(); ++j) std::copy_n(&mesh.control_points[ids[f][j] * d], d, &c[j * d]);
      nodes = bezier::bezier_to_lagrange(face_set, c, d);
    } else {
      double corners[3][3];
      for (int m = 0; m < d; ++m) {
        const int v = proxy.boundary_faces[f * d + m];
        std::copy_n(onto.place(&mesh.control_points[v * d], {v}).begin(), d, corners[m]);
      }
      for (size_t j = 0; j < ids[f].size(); ++j)
        for (int r = 0; r < d; ++r) {
          nodes[j * d + r] = 0.0;
          for (int m = 0; m < d; ++m) nodes[j * d + r] += static_cast<double>(face_set[j][m]) / n * corners[m][r];
        }
    }
    for (size_t j = 0; j < ids[f].size(); ++j) {
      std::vector<int> corners;
      for (int m = 0; m < d; ++m)
        if (face_set[j][m] > 0) corners.push_back(proxy.boundary_faces[f * d + m]);
      std::copy_n(onto.place(&nodes[j * d], corners).begin(), d, &nodes[j * d]);
    }
    ctrl[f] = bezier::lagrange_to_bezier(face_set, nodes, d);
  }
  return ctrl;
}

// The Bernstein values of a face at the points of its order-m lattice (Eq. 6), one row of face_set.size() per lattice point.
std::vector<double> lattice_bernstein_values(const bezier::MultiIndexSet& face_set, int d, int m) {
  const bezier::MultiIndexSet lattice(d - 1, m);
  std::vector<double> values(static_cast<size_t>(lattice.size()) * face_set.size());
  for (int l = 0; l < lattice.size(); ++l) {
    double v[3];
    for (int k = 0; k < d; ++k) v[k] = static_cast<double>(lattice[l][k]) / m;
    bezier::bernstein_values(face_set, v, &values[static_cast<size_t>(l) * face_set.size()]);
  }
  return values;
}

// The largest distance to the domain of the faces' points on the order-m lattice (2n: between the nodes).
double largest_gap(const domain::Domain& domain, int d, int n, const std::vector<std::vector<double>>& ctrl, int m) {
  const bezier::MultiIndexSet face_set(d - 1, n);
  const std::vector<double> values = lattice_bernstein_values(face_set, d, m);
  const int samples = static_cast<int>(values.size()) / face_set.size();
  double gap = 0.0;
#pragma omp parallel for schedule(static) reduction(max : gap)
  for (int f = 0; f < static_cast<int>(ctrl.size()); ++f)
    for (int l = 0; l < samples; ++l) {
      double x[3] = {0, 0, 0};
      for (int j = 0; j < face_set.size(); ++j)
        for (int r = 0; r < d; ++r) x[r] += values[static_cast<size_t>(l) * face_set.size() + j] * ctrl[f][j * d + r];
      gap = std::max(gap, domain.distance_to_boundary(x));
    }
  return gap;
}

// Least squares over the control points of the boundary faces that are not vertices: the sum over
// each face's order-3n lattice of the squared distances to the domain, by Gauss-Newton steps that
// hold each sample's closest point (min Σ_s |Σ_j B_j(u_s) c_j - p_s|², Eq. 6), with a small pull
// toward the previous step's points. Interpolation leaves its error largest between the nodes and of
// alternating sign; the fit spreads it, so the largest gap drops. The matrix is one for the three
// coordinates and every step: factored once.
void fit_faces_least_squares(const domain::Domain& domain, int d, int n, const std::vector<std::vector<int>>& ids, const std::vector<int>& held,
                             std::vector<double>& control_points, int steps) {
  const bezier::MultiIndexSet face_set(d - 1, n);
  const int per_face = face_set.size();
  const std::vector<double> values = lattice_bernstein_values(face_set, d, 3 * n);
  const int samples = static_cast<int>(values.size()) / per_face;
  std::vector<int> column(control_points.size() / d, -1);  // per control point: its unknown, -1 when held
  for (const auto& face : ids)
    for (int j = 0; j < per_face; ++j)
      if (*std::max_element(face_set[j].begin(), face_set[j].begin() + d) < n) column[face[j]] = 0;
  for (int id : held) column[id] = -1;
  std::vector<int> unknown;  // per unknown: its control point, in id order
  for (int id = 0; id < static_cast<int>(column.size()); ++id)
    if (column[id] == 0) column[id] = static_cast<int>(unknown.size()), unknown.push_back(id);
  if (unknown.empty()) return;
  const int next = static_cast<int>(unknown.size());
  std::vector<double> gram(static_cast<size_t>(per_face) * per_face, 0.0);  // Σ_s B_a(u_s) B_b(u_s)
  for (int s = 0; s < samples; ++s)
    for (int a = 0; a < per_face; ++a)
      for (int b = 0; b < per_face; ++b) gram[a * per_face + b] += values[s * per_face + a] * values[s * per_face + b];
  std::vector<Eigen::Triplet<double>> entries;
  for (const auto& face : ids)
    for (int a = 0; a < per_face; ++a)
      for (int b = 0; b < per_face; ++b)
        if (column[face[a]] >= 0 && column[face[b]] >= 0) entries.emplace_back(column[face[a]], column[face[b]], gram[a * per_face + b]);
  Eigen::SparseMatrix<double> normal(next, next);
  normal.setFromTriplets(entries.begin(), entries.end());
  double mean_diagonal = 0.0;
  for (int k = 0; k < next; ++k) mean_diagonal += normal.coeff(k, k) / next;
  const double pull = 1e-3 * mean_diagonal;
  for (int k = 0; k < next; ++k) normal.coeffRef(k, k) += pull;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  const int nfaces = static_cast<int>(ids.size());
  for (int step = 0; step < steps; ++step) {
    // Per sample: its closest point minus the part of the face map that the vertices carry.
    std::vector<double> targets(static_cast<size_t>(nfaces) * samples * d);
#pragma omp parallel for schedule(static)
    for (int f = 0; f < nfaces; ++f)
      for (int s = 0; s < samples; ++s) {
        double x[3] = {0, 0, 0}, fixed[3] = {0, 0, 0};
        for (int j = 0; j < per_face; ++j)
          for (int r = 0; r < d; ++r) {
            const double term = values[s * per_face + j] * control_points[ids[f][j] * d + r];
            x[r] += term;
            if (column[ids[f][j]] < 0) fixed[r] += term;
          }
        const domain::Point p = domain.closest_point(x);
        for (int r = 0; r < d; ++r) targets[(static_cast<size_t>(f) * samples + s) * d + r] = p[r] - fixed[r];
      }
    for (int r = 0; r < d; ++r) {
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(next);
      for (int k = 0; k < next; ++k) rhs[k] = pull * control_points[unknown[k] * d + r];
      for (int f = 0; f < nfaces; ++f)
        for (int s = 0; s < samples; ++s)
          for (int j = 0; j < per_face; ++j)
            if (column[ids[f][j]] >= 0)
              rhs[column[ids[f][j]]] += values[s * per_face + j] * targets[(static_cast<size_t>(f) * samples + s) * d + r];
      const Eigen::VectorXd solution = solver.solve(rhs);
      for (int k = 0; k < next; ++k) control_points[unknown[k] * d + r] = solution[k];
    }
  }
}


std::vector<std::vector<int>> boundary_face_control_points(const mesh::RestrictedDelaunay& proxy, const mesh::BezierMesh& mesh) {
  const int nfaces = static_cast<int>(proxy.face_simplex.size());
  std::vector<std::vector<int>> ids(nfaces);
  for (int f = 0; f < nfaces; ++f) ids[f] = mesh::face_control_points(mesh, proxy.face_simplex[f], &proxy.boundary_faces[f * mesh.dim]);
  return ids;
}

}  // namespace

void interpolate_boundary(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, mesh::BezierMesh& mesh,
                          const FeatureTargets& features) {
  const int d = mesh.dim;
  const int nfaces = static_cast<int>(proxy.face_simplex.size());
  const std::vector<std::vector<int>> ids = boundary_face_control_points(proxy, mesh);
  // Spread nodes fit a smooth boundary best; where the faces are coarse for the curvature (a narrow
  // concave pocket), the straight lattice projects unevenly and the optimized nodes fit better. The
  // placement with the smaller largest gap is kept, for the whole boundary (one choice keeps shared
  // edges shared).
  const NodePlacement onto(domain, proxy, mesh, features);
  std::vector<std::vector<double>> best = interpolating_faces(domain, onto, proxy, mesh, ids, Placement::spread);
  std::vector<std::vector<double>> nearest = interpolating_faces(domain, onto, proxy, mesh, ids, Placement::nearest);
  if (largest_gap(domain, d, mesh.order, nearest, 2 * mesh.order) < largest_gap(domain, d, mesh.order, best, 2 * mesh.order)) best.swap(nearest);
  for (int f = 0; f < nfaces; ++f)
    for (size_t j = 0; j < ids[f].size(); ++j) std::copy_n(&best[f][j * d], d, &mesh.control_points[ids[f][j] * d]);
}

double boundary_gap(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, const mesh::BezierMesh& mesh) {
  const std::vector<std::vector<int>> ids = boundary_face_control_points(proxy, mesh);
  std::vector<std::vector<double>> ctrl(ids.size());
  for (size_t f = 0; f < ids.size(); ++f)
    for (int id : ids[f]) ctrl[f].insert(ctrl[f].end(), &mesh.control_points[id * mesh.dim], &mesh.control_points[id * mesh.dim] + mesh.dim);
  return largest_gap(domain, mesh.dim, mesh.order, ctrl, 4 * mesh.order);
}

void fit_boundary(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, mesh::BezierMesh& mesh, int steps,
                  const FeatureTargets& features) {
  if (steps <= 0) return;
  const std::vector<int> held = features.creases && features.restricted ? crease_control_points(*features.restricted, mesh) : std::vector<int>{};
  fit_faces_least_squares(domain, mesh.dim, mesh.order, boundary_face_control_points(proxy, mesh), held, mesh.control_points, steps);
}

}  // namespace codt::optimize
