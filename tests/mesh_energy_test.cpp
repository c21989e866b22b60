// Whole-mesh E_CODT: shared control points, gathered gradients, and determinism across thread counts.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstring>
#include <set>

#include "energy/codt_energy.hpp"
#include "energy/mesh_energy.hpp"
#include "test_meshes.hpp"

namespace codt::energy {
namespace {

TEST(BezierMesh, SharesControlPointsOfCommonEdgesAndFaces) {
  const testing::SimplexMesh m = testing::make_box_mesh(3, 2, 0.1, 1);
  std::set<std::vector<int>> edges, faces;
  for (size_t s = 0; s < m.simplices.size(); s += 4)
    for (int mask = 0; mask < 16; ++mask) {
      std::vector<int> sub;
      for (int k = 0; k < 4; ++k)
        if (mask >> k & 1) sub.push_back(m.simplices[s + k]);
      std::sort(sub.begin(), sub.end());
      if (sub.size() == 2) edges.insert(sub);
      if (sub.size() == 3) faces.insert(sub);
    }
  const int V = 27, E = static_cast<int>(edges.size()), F = static_cast<int>(faces.size()), T = 48;
  EXPECT_EQ(V - E + F - T, 1);  // Euler characteristic of a ball
  // Interior control points per edge, face and tet: n-1, (n-1)(n-2)/2, (n-1)(n-2)(n-3)/6.
  for (int n = 1; n <= 4; ++n) {
    const mesh::BezierMesh mesh = mesh::make_straight_bezier_mesh(3, n, m.vertices, m.simplices);
    EXPECT_EQ(mesh.num_elements(), T);
    EXPECT_EQ(mesh.num_control_points(),
              V + (n - 1) * E + (n - 1) * (n - 2) / 2 * F + (n - 1) * (n - 2) * (n - 3) / 6 * T);
  }
}

TEST(MeshEnergy, StraightOrderOneMeshSumsTheClosedFormOfEq3) {
  const testing::SimplexMesh m = testing::make_box_mesh(3, 4, 0.2, 2);
  const mesh::BezierMesh mesh = mesh::make_straight_bezier_mesh(3, 1, m.vertices, m.simplices);
  MeshEnergy energy(mesh, make_element_basis(3, 1));
  double expected = 0.0;
  for (size_t s = 0; s < m.simplices.size(); s += 4) {
    double v[12];
    for (int k = 0; k < 4; ++k)
      for (int r = 0; r < 3; ++r) v[k * 3 + r] = m.vertices[m.simplices[s + k] * 3 + r];
    expected += odt_energy_closed_form(3, v);
  }
  EXPECT_NEAR(energy.energy(mesh.control_points, nullptr, 2), expected, 1e-12 * expected);
}

TEST(MeshEnergy, GradientMatchesFiniteDifferencesThroughSharedControlPoints) {
  for (int d = 2; d <= 3; ++d) {
    const mesh::BezierMesh mesh = testing::make_curved_box_mesh(d, 3, 2, 0.2, 0.1, 3);
    const testing::WavySizing wavy(d);
    MeshEnergy energy(mesh, make_element_basis(d, 3, 4));
    std::vector<double> grad;
    energy.energy_gradient(mesh.control_points, &wavy, 2, grad);
    double diff = 0.0, norm = 0.0;
    const double h = 1e-6;
    for (size_t k = 0; k < mesh.control_points.size(); k += 5) {  // a spread-out fifth of the coordinates
      std::vector<double> p = mesh.control_points, m = mesh.control_points;
      p[k] += h;
      m[k] -= h;
      const double fd = (energy.energy(p, &wavy, 2) - energy.energy(m, &wavy, 2)) / (2 * h);
      diff += (fd - grad[k]) * (fd - grad[k]);
      norm += grad[k] * grad[k];
    }
    EXPECT_LE(std::sqrt(diff / norm), 1e-6) << "d=" << d;
  }
}

TEST(MeshEnergy, OneAndTwoThreadsGiveBitwiseIdenticalEnergyAndGradient) {
  for (int d = 2; d <= 3; ++d)
    for (int n : {1, 3}) {
      const int cells = d == 3 ? 6 : 24;  // 1296 tetrahedra, 1152 triangles
      const mesh::BezierMesh mesh = testing::make_curved_box_mesh(d, n, cells, 0.25, 0.1, 4);
      ASSERT_GE(mesh.num_elements(), 1000);
      const testing::WavySizing wavy(d);
      MeshEnergy energy(mesh, make_element_basis(d, n, 2));
      std::vector<double> g1, g2;
      const double e1 = energy.energy_gradient(mesh.control_points, &wavy, 1, g1);
      const double e2 = energy.energy_gradient(mesh.control_points, &wavy, 2, g2);
      EXPECT_EQ(std::memcmp(&e1, &e2, sizeof e1), 0) << "d=" << d << " n=" << n;
      ASSERT_EQ(g1.size(), g2.size());
      EXPECT_EQ(std::memcmp(g1.data(), g2.data(), g1.size() * sizeof(double)), 0) << "d=" << d << " n=" << n;
      const double e_only = energy.energy(mesh.control_points, &wavy, 2);
      EXPECT_EQ(std::memcmp(&e1, &e_only, sizeof e1), 0);
    }
}

}  // namespace
}  // namespace codt::energy
