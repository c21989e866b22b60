// CGAL's own pipeline on the unit sphere, for comparison with codt at the same vertex count:
// make_mesh_3 (Delaunay refinement), then odt_optimize_mesh_3 and exude_mesh_3. Prints one line:
// vertices, tetrahedra, min and max dihedral angle, tetrahedra with an angle under 20 degrees.
// Usage: cgal_odt_sphere [VERTICES]   (built by scripts/bench, not by the tests)
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
namespace params = CGAL::parameters;

double sphere(const K::Point_3& p) { return p.x() * p.x() + p.y() * p.y() + p.z() * p.z() - 1.0; }

C3t3 mesh(const Domain& domain, double size, bool optimize) {
  const Criteria criteria(params::facet_angle = 30, params::facet_size = size, params::facet_distance = size / 10,
                          params::cell_radius_edge_ratio = 2, params::cell_size = size);
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude());
  if (optimize) {
    CGAL::odt_optimize_mesh_3(c3t3, domain, params::max_iteration_number = 100);
    CGAL::exude_mesh_3(c3t3, params::sliver_bound = 0);
  }
  return c3t3;
}

double dihedral(const K::Point_3& a, const K::Point_3& b, const K::Point_3& c, const K::Point_3& d) {
  return std::abs(CGAL::approximate_dihedral_angle(a, b, c, d));  // at edge ab, between faces abc and abd
}

int main(int argc, char** argv) {
  const int target = argc > 1 ? std::atoi(argv[1]) : 1000;
  const Domain domain = Domain::create_implicit_mesh_domain(sphere, K::Sphere_3(CGAL::ORIGIN, 4.0), params::relative_error_bound = 1e-8);
  double lo = 0.02, hi = 1.0;  // cell and facet size giving about `target` vertices
  for (int it = 0; it < 14; ++it) {
    const double mid = std::sqrt(lo * hi);
    (mesh(domain, mid, false).triangulation().number_of_vertices() > static_cast<size_t>(target) ? lo : hi) = mid;
  }
  const C3t3 c3t3 = mesh(domain, hi, true);
  double min_angle = 180, max_angle = 0;
  int below20 = 0, cells = 0;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c, ++cells) {
    const K::Point_3 p[4] = {c->vertex(0)->point().point(), c->vertex(1)->point().point(), c->vertex(2)->point().point(),
                             c->vertex(3)->point().point()};
    static const int e[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
    double lo_c = 180, hi_c = 0;
    for (const auto& k : e) {
      const double a = dihedral(p[k[0]], p[k[1]], p[k[2]], p[k[3]]);
      lo_c = std::min(lo_c, a), hi_c = std::max(hi_c, a);
    }
    min_angle = std::min(min_angle, lo_c), max_angle = std::max(max_angle, hi_c);
    below20 += lo_c < 20;
  }
  std::printf("cgal odt+exude  vertices %zu  tetrahedra %d  min dihedral %.2f  max dihedral %.2f  under 20 deg %d\n",
              c3t3.triangulation().number_of_vertices(), cells, min_angle, max_angle, below20);
}
