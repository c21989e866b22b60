#pragma once
// Certified validity of a curved mesh: elements whose det J is not certified positive are pulled
// back toward their straight proxies, which are positively oriented.
#include "mesh/bezier_mesh.hpp"

namespace codt::optimize {

struct RepairStats {
  int elements = 0;  ///< elements that were not certified valid before the repair
  int passes = 0;
};

/// Each pass certifies every element (Bernstein coefficients of det J with subdivision) and moves the
/// non-corner control points of each element that is not certified halfway to their straight
/// positions (lattice points of their edge, face or element: shared points move together). After
/// `max_passes` halvings the remaining ones are made straight. Returns what it did.
RepairStats repair_invalid_elements(mesh::BezierMesh& mesh, int max_passes = 8);

}  // namespace codt::optimize
