#pragma once
// Sliver perturbation (Tournois, Srinivasan, Alliez, "Perturbing slivers in 3D Delaunay meshes",
// IMR 2009): small vertex moves that let the Delaunay connectivity of the proxies drop its slivers.
#include <functional>
#include <vector>

#include "domain/domain.hpp"
#include "mesh/proxy_delaunay.hpp"

namespace codt::optimize {

struct PerturbationSettings {
  double target_deg = 25.0;  ///< perturb simplices whose angle quality min(θ_min, 0.64 (180° - θ_max)) is below this
  int passes = 4;            ///< passes over the slivers
  int trials = 16;           ///< random moves tried per sliver per pass
  int budget = 1500;         ///< random moves tried in all at 1000 vertices, scaled by 1000 / vertices (a trial
                             ///< that passes the local check re-restricts the whole triangulation), at least 100
  double max_move = 0.15;    ///< largest move, times the local size h
  unsigned seed = 1;
  mesh::RestrictionOptions restriction;
};

struct PerturbationStats {
  int slivers_before = 0, slivers_after = 0, moves = 0;
  double min_angle_before = 0.0, min_angle_after = 0.0;
};

/// Moves the vertices of slivers (boundary vertices by a tenth of the step) when the worst dihedral angle of the simplices around the sliver's vertices improves, keeping
/// the connectivity Delaunay and restricted. `h` gives the local size at a point. Updates x and proxy.
PerturbationStats perturb_slivers(const domain::Domain& domain, std::vector<double>& x, mesh::RestrictedDelaunay& proxy,
                                  const std::function<double(const double*)>& h, const PerturbationSettings& settings);

}  // namespace codt::optimize
