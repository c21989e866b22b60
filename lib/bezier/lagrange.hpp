#pragma once
// Exact conversion between Bézier control points and Lagrange nodes on the equispaced lattice
// (the nodes that Gmsh MSH and VTK Lagrange cells store).
#include <vector>

#include "bezier/multi_index.hpp"

namespace codt::bezier {

/// Barycentric coordinates i/n of the lattice node of each multi-index, (d+1) per node, set order.
std::vector<double> lattice_nodes(const MultiIndexSet& set);

/// Lagrange node values x_j = φ(j/n) = Σ_i c_i B_i^n(j/n) (Eq. 9 at the lattice).
/// ctrl and the result: set.size() entries of `width` doubles.
std::vector<double> bezier_to_lagrange(const MultiIndexSet& set, const std::vector<double>& ctrl, int width);

/// The control points whose map interpolates the given lattice values: solves V c = x with
/// V_ji = B_i^n(j/n), a fixed matrix per (d, n) factorized once.
std::vector<double> lagrange_to_bezier(const MultiIndexSet& set, const std::vector<double>& nodes, int width);

}  // namespace codt::bezier
