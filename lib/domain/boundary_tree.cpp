#include "domain/boundary_tree.hpp"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <vector>

namespace codt::domain {

using K = CGAL::Simple_cartesian<double>;
using TriangleIt = std::vector<K::Triangle_3>::const_iterator;
using SegmentIt = std::vector<K::Segment_3>::const_iterator;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, TriangleIt>>>;
using SegmentTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, SegmentIt>>>;

struct BoundaryTree::Impl {
  std::vector<K::Triangle_3> triangles;  // 3D boundary
  std::vector<K::Segment_3> segments;    // 2D boundary, at z = 0
  std::unique_ptr<TriangleTree> triangle_tree;
  std::unique_ptr<SegmentTree> segment_tree;
};

namespace {

K::Point_3 vertex(const BoundaryMesh& m, int id) {
  const double* v = &m.vertices[id * m.dim];
  return K::Point_3(v[0], v[1], m.dim == 3 ? v[2] : 0.0);
}

}  // namespace

BoundaryTree::BoundaryTree(const BoundaryMesh& mesh) : impl_(std::make_unique<Impl>()), mesh_(mesh) {
  const int d = mesh.dim;
  const int ncells = static_cast<int>(mesh.cells.size()) / d;
  if (d == 3) {
    for (int c = 0; c < ncells; ++c)
      impl_->triangles.emplace_back(vertex(mesh, mesh.cells[3 * c]), vertex(mesh, mesh.cells[3 * c + 1]),
                                    vertex(mesh, mesh.cells[3 * c + 2]));
    impl_->triangle_tree = std::make_unique<TriangleTree>(impl_->triangles.cbegin(), impl_->triangles.cend());
    impl_->triangle_tree->accelerate_distance_queries();
  } else {
    for (int c = 0; c < ncells; ++c)
      impl_->segments.emplace_back(vertex(mesh, mesh.cells[2 * c]), vertex(mesh, mesh.cells[2 * c + 1]));
    impl_->segment_tree = std::make_unique<SegmentTree>(impl_->segments.cbegin(), impl_->segments.cend());
    impl_->segment_tree->accelerate_distance_queries();
  }
}

BoundaryTree::~BoundaryTree() = default;

BoundaryTree::Closest BoundaryTree::closest(const double* x) const {
  const K::Point_3 q(x[0], x[1], mesh_.dim == 3 ? x[2] : 0.0);
  Closest out;
  K::Point_3 p;
  if (mesh_.dim == 3) {
    const auto [point, it] = impl_->triangle_tree->closest_point_and_primitive(q);
    p = point;
    out.cell = static_cast<int>(it - impl_->triangles.cbegin());
  } else {
    const auto [point, it] = impl_->segment_tree->closest_point_and_primitive(q);
    p = point;
    out.cell = static_cast<int>(it - impl_->segments.cbegin());
  }
  out.point = {p.x(), p.y(), mesh_.dim == 3 ? p.z() : 0.0};
  out.distance = std::sqrt(CGAL::squared_distance(q, p));
  return out;
}

Point BoundaryTree::cell_normal(int cell) const {
  if (mesh_.dim == 2) {
    const K::Segment_3& s = impl_->segments[cell];
    const double dx = s.target().x() - s.source().x(), dy = s.target().y() - s.source().y();
    const double l = std::hypot(dx, dy);
    return {dy / l, -dx / l, 0.0};  // a counter-clockwise outer loop has the domain on its left
  }
  const K::Vector_3 n = CGAL::normal(impl_->triangles[cell][0], impl_->triangles[cell][1], impl_->triangles[cell][2]);
  const double l = std::sqrt(n.squared_length());
  return {n.x() / l, n.y() / l, n.z() / l};
}

BoundaryProjection BoundaryTree::project(const double* x, bool x_inside, double on_boundary_tolerance) const {
  const Closest c = closest(x);
  BoundaryProjection out;
  out.point = c.point;
  out.distance = c.distance;
  if (c.distance > on_boundary_tolerance) {
    const double sign = x_inside ? -1.0 : 1.0;
    for (int r = 0; r < mesh_.dim; ++r) out.normal[r] = sign * (x[r] - c.point[r]) / c.distance;
  } else {
    out.normal = cell_normal(c.cell);
  }
  return out;
}

}  // namespace codt::domain
