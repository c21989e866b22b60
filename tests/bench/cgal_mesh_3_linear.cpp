// CGAL Mesh_3's own linear mesh of a surface model at a vertex count, for scripts/bench's curved-
// against-linear table: a polyhedral domain with its creases (60 degrees) protected, make_mesh_3 with
// perturbation and exudation, the size scaled until the mesh has the asked count within 5 %. Writes
// the tetrahedra as Gmsh MSH 2.2 (measured then by `codt report --domain`) and prints one line:
// vertices, tetrahedra, seconds of the last refinement.
// Usage: cgal_mesh_3_linear MODEL.off VERTICES OUT.msh   (built by scripts/bench, not by the tests)
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_polyhedron_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/make_mesh_3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, Domain::Corner_index, Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
namespace params = CGAL::parameters;

C3t3 mesh(const Domain& domain, double size) {
  const Criteria criteria(params::edge_size = size, params::facet_angle = 30, params::facet_size = size,
                          params::facet_distance = size / 10, params::cell_radius_edge_ratio = 2, params::cell_size = size);
  CGAL::get_default_random() = CGAL::Random(1);
  return CGAL::make_mesh_3<C3t3>(domain, criteria);
}

// The vertices of the cells in the complex (values: 0, for numbering).
std::map<Tr::Vertex_handle, int> used_vertices(const C3t3& c3t3) {
  std::map<Tr::Vertex_handle, int> used;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    for (int k = 0; k < 4; ++k) used.emplace(c->vertex(k), 0);
  return used;
}

void write_msh(const C3t3& c3t3, const char* path) {
  std::map<Tr::Vertex_handle, int> id = used_vertices(c3t3);
  std::ofstream out(path);
  out.precision(17);
  out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << id.size() << "\n";
  int next = 1;
  for (auto& [v, i] : id) {
    i = next++;
    const auto p = v->point().point();
    out << i << " " << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  out << "$EndNodes\n$Elements\n" << c3t3.number_of_cells_in_complex() << "\n";
  int e = 1;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    const bool positive = CGAL::orientation(c->vertex(0)->point().point(), c->vertex(1)->point().point(), c->vertex(2)->point().point(),
                                            c->vertex(3)->point().point()) == CGAL::POSITIVE;
    const int a = positive ? 0 : 1, b = positive ? 1 : 0;
    out << e++ << " 4 2 1 1 " << id[c->vertex(a)] << " " << id[c->vertex(b)] << " " << id[c->vertex(2)] << " " << id[c->vertex(3)] << "\n";
  }
  out << "$EndElements\n";
}

// Secant steps on log(count) against log(size) until the mesh has `wanted` vertices within 5 %.
bool calibrated(const Domain& domain, int wanted, double diagonal, C3t3& c3t3, double& seconds) {
  double size = diagonal / std::cbrt(wanted), slope = -2.5, last_log_size = NAN, last_log_n = NAN;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const auto t0 = std::chrono::steady_clock::now();
    c3t3 = mesh(domain, size);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double n = static_cast<double>(used_vertices(c3t3).size());
    if (std::abs(n / wanted - 1) < 0.05) return true;
    if (!std::isnan(last_log_size)) {
      const double secant = (std::log(n) - last_log_n) / (std::log(size) - last_log_size);
      if (secant < -0.5 && secant > -6) slope = secant;
    }
    last_log_size = std::log(size), last_log_n = std::log(n);
    size *= std::exp((std::log(static_cast<double>(wanted)) - std::log(n)) / slope);
  }
  return false;
}

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: cgal_mesh_3_linear MODEL.off VERTICES OUT.msh\n");
    return 1;
  }
  Polyhedron polyhedron;
  std::ifstream in(argv[1]);
  if (!(in >> polyhedron)) {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 2;
  }
  const int wanted = std::atoi(argv[2]);
  const auto box = CGAL::Polygon_mesh_processing::bbox(polyhedron);
  const double diagonal = std::sqrt(std::pow(box.xmax() - box.xmin(), 2) + std::pow(box.ymax() - box.ymin(), 2) + std::pow(box.zmax() - box.zmin(), 2));
  Domain with_features(polyhedron);
  with_features.detect_features(60);
  double seconds = 0;
  C3t3 c3t3;
  // Many short creases can hold the count above the budget at any size: then without features.
  if (!calibrated(with_features, wanted, diagonal, c3t3, seconds)) {
    const Domain plain(polyhedron);
    calibrated(plain, wanted, diagonal, c3t3, seconds);
  }
  write_msh(c3t3, argv[3]);
  std::printf("%zu %zu %.2f\n", used_vertices(c3t3).size(), static_cast<size_t>(c3t3.number_of_cells_in_complex()), seconds);
  return 0;
}
