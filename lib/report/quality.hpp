#pragma once
// Quality of straight (proxy) simplices and the two-sided Hausdorff distance of a mesh boundary.
#include <vector>

#include "domain/domain.hpp"
#include "mesh/proxy_delaunay.hpp"

namespace codt::report {

struct ProxyQuality {
  double min_angle_deg = 180.0;  ///< dihedral angles of tetrahedra, angles of triangles
  double max_angle_deg = 0.0;
  int below_20_deg = 0;          ///< simplices with an angle under 20°
  double min_scaled_jacobian = 1.0;
  std::vector<double> scaled_jacobian;  ///< per simplex: min over corners, 1 for the regular simplex
};

ProxyQuality proxy_quality(int dim, const std::vector<double>& vertices, const std::vector<int>& simplices);

struct Hausdorff {
  double mesh_to_domain = 0.0;  ///< max over dense samples of the mesh boundary of the distance to the domain
  double domain_to_mesh = 0.0;  ///< max over domain samples of the distance to the mesh boundary
  double mean = 0.0;            ///< mean of both sample sets' distances
  double two_sided() const { return std::max(mesh_to_domain, domain_to_mesh); }
};

/// Two-sided Hausdorff distance between the straight boundary faces (dim ids each) and the domain's
/// boundary: `per_edge` samples along each face edge (a lattice on each face) one way, `domain_samples`
/// boundary samples of the domain the other way.
Hausdorff boundary_hausdorff(const domain::Domain& domain, const std::vector<double>& vertices, const std::vector<int>& faces,
                             int per_edge, int domain_samples, unsigned seed);

}  // namespace codt::report
