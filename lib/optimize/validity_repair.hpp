#pragma once
// Certified validity of a curved mesh: elements whose det J is not certified positive are pulled
// back toward the straight proxies of a reference state, which are positively oriented.
#include <vector>

#include "mesh/bezier_mesh.hpp"

namespace codt::optimize {

struct RepairStats {
  int elements = 0;  ///< elements that were not certified valid before the repair
  int passes = 0;
};

/// Each pass certifies every element (Bernstein coefficients of det J with subdivision) and moves every
/// control point of each element that is not certified toward its straight reference position: the
/// lattice point of its edge, face or element between the reference corners, `reference` holding the
/// control points of a state whose straight proxies are positive (the Delaunay proxy before the boundary
/// interpolation moved vertices). Shared points move together. The first `halving_passes` go halfway,
/// the later ones all the way, until every element is certified or nothing is left to move.
RepairStats repair_invalid_elements(mesh::BezierMesh& mesh, const std::vector<double>& reference, int halving_passes = 8);

}  // namespace codt::optimize
