#include "optimize/boundary_interpolation.hpp"

#include <algorithm>
#include <cmath>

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

// New control points of every boundary face (in face_control_points order) for one placement. Every
// face reads the mesh before any is written; a node on a shared edge depends on that edge only, so
// shared control points get one position.
std::vector<std::vector<double>> interpolating_faces(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy,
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
      for (int m = 0; m < d; ++m) std::copy_n(domain.closest_point(&mesh.control_points[proxy.boundary_faces[f * d + m] * d]).begin(), d, corners[m]);
      for (size_t j = 0; j < ids[f].size(); ++j)
        for (int r = 0; r < d; ++r) {
          nodes[j * d + r] = 0.0;
          for (int m = 0; m < d; ++m) nodes[j * d + r] += static_cast<double>(face_set[j][m]) / n * corners[m][r];
        }
    }
    for (size_t j = 0; j < ids[f].size(); ++j) std::copy_n(domain.closest_point(&nodes[j * d]).begin(), d, &nodes[j * d]);
    ctrl[f] = bezier::lagrange_to_bezier(face_set, nodes, d);
  }
  return ctrl;
}

// The largest distance to the domain of the faces' points on the order-2n lattice (between the nodes).
double largest_gap(const domain::Domain& domain, int d, int n, const std::vector<std::vector<double>>& ctrl) {
  const bezier::MultiIndexSet face_set(d - 1, n), lattice(d - 1, 2 * n);
  std::vector<double> values(static_cast<size_t>(lattice.size()) * face_set.size());
  for (int l = 0; l < lattice.size(); ++l) {
    double v[3];
    for (int m = 0; m < d; ++m) v[m] = static_cast<double>(lattice[l][m]) / (2 * n);
    bezier::bernstein_values(face_set, v, &values[static_cast<size_t>(l) * face_set.size()]);  // Eq. (6)
  }
  double gap = 0.0;
#pragma omp parallel for schedule(static) reduction(max : gap)
  for (int f = 0; f < static_cast<int>(ctrl.size()); ++f)
    for (int l = 0; l < lattice.size(); ++l) {
      double x[3] = {0, 0, 0};
      for (int j = 0; j < face_set.size(); ++j)
        for (int r = 0; r < d; ++r) x[r] += values[static_cast<size_t>(l) * face_set.size() + j] * ctrl[f][j * d + r];
      gap = std::max(gap, domain.distance_to_boundary(x));
    }
  return gap;
}

}  // namespace

void interpolate_boundary(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, mesh::BezierMesh& mesh) {
  const int d = mesh.dim;
  const int nfaces = static_cast<int>(proxy.face_simplex.size());
  std::vector<std::vector<int>> ids(nfaces);
  for (int f = 0; f < nfaces; ++f) ids[f] = mesh::face_control_points(mesh, proxy.face_simplex[f], &proxy.boundary_faces[f * d]);
  // Spread nodes fit a smooth boundary best; where the faces are coarse for the curvature (a narrow
  // concave pocket), the straight lattice projects unevenly and the optimized nodes fit better. The
  // placement with the smaller largest gap is kept, for the whole boundary (one choice keeps shared
  // edges shared).
  std::vector<std::vector<double>> best = interpolating_faces(domain, proxy, mesh, ids, Placement::spread);
  std::vector<std::vector<double>> nearest = interpolating_faces(domain, proxy, mesh, ids, Placement::nearest);
  if (largest_gap(domain, d, mesh.order, nearest) < largest_gap(domain, d, mesh.order, best)) best.swap(nearest);
  for (int f = 0; f < nfaces; ++f)
    for (size_t j = 0; j < ids[f].size(); ++j) std::copy_n(&best[f][j * d], d, &mesh.control_points[ids[f][j] * d]);
}

}  // namespace codt::optimize
