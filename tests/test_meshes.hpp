#pragma once
// Meshes and fields shared by the tests and the benchmark.
#include <random>
#include <string>
#include <vector>

#include "mesh/bezier_mesh.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::testing {

struct SimplexMesh {
  int dim = 3;
  std::vector<double> vertices;  ///< dim coordinates each
  std::vector<int> simplices;    ///< dim + 1 vertex ids each, positively oriented
};

/// The unit square / cube cut into cells^dim cells, each split into 2 triangles or 6 tetrahedra
/// (Kuhn), interior vertices moved by up to `jitter` cell widths, seeded.
SimplexMesh make_box_mesh(int dim, int cells, double jitter, unsigned seed);

/// A random positively oriented straight simplex: (d+1) × d coordinates in [-1, 1]^d, not flat.
std::vector<double> random_simplex(int dim, std::mt19937& rng);

/// Control points of an order-n element over a random simplex, with the non-corner control points
/// moved by up to `curving` times the simplex size: a curved element, valid when curving is small.
std::vector<double> random_curved_element(int dim, int order, double curving, std::mt19937& rng);

/// The Bézier mesh of make_box_mesh at order n, its non-vertex control points moved by up to
/// `curving` cell widths.
mesh::BezierMesh make_curved_box_mesh(int dim, int order, int cells, double jitter, double curving, unsigned seed);

/// Writes an OFF file of the torus of radii R (core circle) and r (tube) about the z axis: nu × nv
/// vertices, each quad split in two, oriented outward.
void write_torus_off(const std::string& path, double R, double r, int nu, int nv);

/// h(x) = 1 + 0.3 sin(2 x_0) cos(3 x_1) + 0.2 x_{d-1}²: smooth, positive, non-polynomial.
class WavySizing : public sizing::SizingField {
 public:
  explicit WavySizing(int dim) : dim_(dim) {}
  double value_and_gradient(const double* x, double* grad) const override;

 private:
  int dim_;
};

}  // namespace codt::testing
