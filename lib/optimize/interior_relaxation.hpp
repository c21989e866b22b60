#pragma once
// The interior of a curved mesh relaxed under E_CODT with its boundary held: the step after the
// boundary interpolation, which distorts the elements along the boundary.
#include <vector>

#include "energy/mesh_energy.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::optimize {

/// L-BFGS (history 5) with an Armijo backtracking search on E_CODT alone — a true gradient, so the
/// search needs no merit function — over the control points not marked in `fixed` (one flag per
/// control point). Stops after `iterations` steps or when no step decreases the energy. Returns the
/// number of steps taken.
int relax_interior(energy::MeshEnergy& energy, std::vector<double>& x, const std::vector<char>& fixed, const sizing::SizingField* sizing,
                   int threads, int iterations);

}  // namespace codt::optimize
