#pragma once
// Quality of straight (proxy) simplices and the two-sided Hausdorff distance of a mesh boundary.
#include <algorithm>
#include <string>
#include <vector>

#include "bezier/jacobian_determinant.hpp"
#include "domain/domain.hpp"
#include "mesh/bezier_mesh.hpp"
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
  domain::Point mesh_to_domain_at{0, 0, 0};  ///< the mesh boundary point farthest from the domain's boundary
  domain::Point domain_to_mesh_at{0, 0, 0};  ///< the domain boundary point farthest from the mesh's boundary
  std::vector<double> face_distance;         ///< per face, the largest of its lattice points' and its closest domain samples' distances
  std::vector<domain::Point> face_farthest_at;  ///< per face, the point of that distance: a lattice point or a domain sample
  double two_sided() const { return std::max(mesh_to_domain, domain_to_mesh); }
};

/// Per element, the sign certificate of det J from its Bernstein coefficients with subdivision
/// (Johnen, Remacle, Geuzaine 2013; bezier::classify_jacobian), and the counts.
struct Certificates {
  int valid = 0, invalid = 0, uncertain = 0;
  std::vector<bezier::JacobianSign> signs;
};
Certificates certify(const mesh::BezierMesh& mesh);
std::string to_string(bezier::JacobianSign sign);

/// Per element of a Bézier mesh of any order: the scaled Jacobian, min over a lattice of points
/// (order 2n, corners included) and over the element's corners k of det(t_1..t_d) / Π‖t_j‖ with
/// t_j = ∂φ/∂u_{k+j} - ∂φ/∂u_k, normalized to 1 on the regular simplex. At order 1 the tangents are
/// the edge vectors: the corner scaled Jacobian of proxy_quality.
std::vector<double> element_scaled_jacobians(const mesh::BezierMesh& mesh);

/// The scaled Jacobian of one element (as element_scaled_jacobians), the Bernstein derivatives at the
/// order-2n lattice evaluated once for a (dim, order).
class ScaledJacobianSampler {
 public:
  ScaledJacobianSampler(int dim, int order);
  double operator()(const mesh::BezierMesh& mesh, int element) const;

 private:
  int dim_, nctrl_, nsamples_ = 0;
  std::vector<double> deriv_;
};

/// The curved boundary faces (dim ids each, with their elements) cut into a straight lattice of
/// `per_edge` segments per edge, its vertices on the curved faces. Face f owns cells
/// [f · cells_per_face, (f + 1) · cells_per_face).
domain::BoundaryMesh refine_boundary(const mesh::BezierMesh& mesh, const std::vector<int>& faces, const std::vector<int>& face_element,
                                     int per_edge);

/// The report's density of Hausdorff samples for an order-n mesh: lattice segments per boundary face
/// edge, and domain samples for `faces` boundary faces.
inline int hausdorff_lattice(int order) { return 8 * order; }
inline int hausdorff_samples(int faces, int order) { return std::max(20000, 40 * faces * order); }

/// How the domain's side of the Hausdorff distance samples the domain's boundary.
enum class DomainSampling {
  random,  ///< `domain_samples` random samples (seeded)
  facets,  ///< where the boundary is a mesh: points on every cell (below), the same whatever the seed
};

/// Two-sided Hausdorff distance between the curved boundary faces of `mesh` and the domain's boundary.
/// Mesh to domain: the vertices of the `per_edge` lattice on every face, projected onto the domain.
/// Domain to mesh: samples of the domain's boundary, each against its closest lattice triangle
/// (segment), then against the curved face itself by Gauss-Newton from there, so that the lattice's
/// chord error does not inflate the figure. With DomainSampling::facets, where the boundary is a mesh
/// (a surface or loops from a file), the samples are every cell's corners, edges and inside at the
/// spacing of about `domain_samples` points, then four times finer on the cells within half the
/// farthest, farthest first, up to as many points again; else `domain_samples` random samples.
Hausdorff boundary_hausdorff(const domain::Domain& domain, const mesh::BezierMesh& mesh, const std::vector<int>& faces,
                             const std::vector<int>& face_element, int per_edge, int domain_samples, unsigned seed,
                             DomainSampling sampling);

/// The report's two-sided Hausdorff distance (its "hausdorff" figures): boundary_hausdorff at the
/// report's lattice and sample counts, both `density` times finer (lattice segments per face edge;
/// domain samples by density^(d-1)), on the domain's facets where its boundary is a mesh.
Hausdorff reported_hausdorff(const domain::Domain& domain, const mesh::BezierMesh& mesh, const std::vector<int>& faces,
                             const std::vector<int>& face_element, unsigned seed, int density = 1);

/// Sharp features against the mesh (3D), sampled along their length (curved edges at `per_edge`
/// points): from the input's crease polylines (at `angle_deg`) to the mesh's boundary edges (is there
/// a mesh edge along each crease?), and from the mesh's own crease edges (where the normals of the two
/// curved faces at the edge's midpoint differ by more than angle_deg) to the input's creases (is each
/// sharp mesh edge on a crease?).
struct CreaseFit {
  int creases = 0, corners = 0;  ///< of the input
  int mesh_crease_edges = 0;
  double crease_to_mesh = 0.0;  ///< max over crease samples of the distance to the mesh's boundary edges
  double mesh_to_crease = 0.0;  ///< max over the mesh's crease edge samples of the distance to the creases (inf: none)
};
CreaseFit crease_fit(const domain::Domain& domain, const mesh::BezierMesh& mesh, const std::vector<int>& faces,
                     const std::vector<int>& face_element, double angle_deg, int per_edge);

}  // namespace codt::report
