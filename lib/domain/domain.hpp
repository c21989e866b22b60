#pragma once
// The domain oracle: everything the mesher knows of the domain, whatever the input (a surface mesh,
// an implicit expression, a 2D boundary file). Modelled on CGAL's MeshDomain_3 concept.
#include <array>
#include <string>
#include <vector>

namespace codt::domain {

using Point = std::array<double, 3>;  ///< unused trailing coordinates are 0 in 2D

struct BoundingBox {
  Point min{0, 0, 0};
  Point max{0, 0, 0};
  /// Length of the longest diagonal: the yardstick every tolerance and Hausdorff figure is relative to.
  double diagonal() const;
};

/// The closest boundary point of a query point, the outward unit normal there, and the distance.
struct BoundaryProjection {
  Point point{0, 0, 0};
  Point normal{0, 0, 0};
  double distance = 0.0;
};

/// Sharp features of the boundary: crease edges (dihedral angle sharper than a threshold) and corners.
struct SharpFeatures {
  std::vector<std::array<Point, 2>> crease_edges;
  std::vector<Point> corners;  ///< vertices where three or more crease edges meet, or a crease ends
};

/// The crease edges chained into polylines that end at corners (or close on themselves: first point
/// repeated last), in a deterministic order.
std::vector<std::vector<Point>> crease_polylines(const SharpFeatures& features);

/// The Euclidean distance between a and b (dim coordinates each).
double distance(const double* a, const double* b, int dim);

/// The point of the segment [a, b] closest to p (3 coordinates each).
Point closest_point_on_segment(const double* p, const double* a, const double* b);

/// Distance from p to the segment [a, b] (3 coordinates each).
double point_segment_distance(const double* p, const double* a, const double* b);

/// Length of a polyline.
double polyline_length(const std::vector<Point>& polyline);

/// A straight-sided boundary: triangles in 3D, segments in 2D (vertices with `dim` coordinates each).
struct BoundaryMesh {
  int dim = 3;
  std::vector<double> vertices;
  std::vector<int> cells;  ///< dim vertex ids each, oriented so that the normal points out
};

class Domain {
 public:
  Domain() = default;
  Domain(const Domain&) = delete;  // domains hold trees that point into their own boundary meshes
  Domain& operator=(const Domain&) = delete;
  virtual ~Domain() = default;
  virtual int dimension() const = 0;
  virtual BoundingBox bounding_box() const = 0;
  /// True where x (dimension() coordinates) is strictly inside.
  virtual bool inside(const double* x) const = 0;
  /// Closest point on the boundary, outward normal and distance.
  virtual BoundaryProjection project(const double* x) const = 0;
  /// The closest boundary point alone: no inside test for the normal's sign, so cheaper on meshes.
  virtual Point closest_point(const double* x) const { return project(x).point; }
  /// Distance from x to the boundary (through closest_point).
  double distance_to_boundary(const double* x) const;
  /// n points on the boundary, uniform by area (3D) or length (2D), n × dimension() coordinates.
  virtual std::vector<double> boundary_samples(int n, unsigned seed) const = 0;
  /// Volume (3D) or area (2D) of the domain.
  virtual double volume() const = 0;
  /// Area (3D) or length (2D) of the boundary.
  virtual double boundary_measure() const = 0;
  /// Crease edges sharper than `angle_deg` (the angle between the normals of the two faces) and corners.
  virtual SharpFeatures sharp_features(double angle_deg) const = 0;
  /// Number of connected components of the boundary.
  virtual int boundary_components() const = 0;
  /// One line saying what the domain is (file name or expression).
  virtual std::string description() const = 0;
  /// A straight, closed, outward-oriented approximation of the boundary: the input surface or loops
  /// themselves, or the polygonization of an implicit domain (its vertices on the boundary).
  virtual const BoundaryMesh& boundary_mesh() const = 0;
  /// True when boundary_mesh() is the boundary itself (a surface or loops read from a file), false when
  /// it only approximates it (the polygonization of an implicit domain).
  virtual bool boundary_mesh_is_exact() const { return false; }
};

/// Samples uniform by measure on a straight boundary mesh (used by every domain kind).
std::vector<double> sample_boundary_mesh(const BoundaryMesh& mesh, int n, unsigned seed);

/// Area (3D) or length (2D) of cell c of a straight boundary mesh.
double boundary_cell_measure(const BoundaryMesh& mesh, int c);

/// Total area (3D) or length (2D) of a straight boundary mesh.
double boundary_mesh_measure(const BoundaryMesh& mesh);

/// Volume (3D) or area (2D) enclosed by a closed, outward-oriented boundary mesh (divergence theorem).
double boundary_mesh_enclosed_volume(const BoundaryMesh& mesh);

}  // namespace codt::domain
