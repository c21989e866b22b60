// The CGAL-heavy part of the domains: surface reading, repair checks, AABB tree, inside test.
#include "domain/surface_domain.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <boost/property_map/property_map.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/verify.hpp"
#include "domain/boundary_tree.hpp"
#include "mesh/simplex_faces.hpp"

namespace codt::domain {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point3>;
using Polygon = std::vector<std::size_t>;

struct SurfaceDomain::Impl {
  Mesh mesh;
  std::unique_ptr<BoundaryTree> tree;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, Kernel>> side;
};

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string format_point(const Point3& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// A binary STL is 80 header bytes, a 32-bit triangle count and 50 bytes per triangle. Returns true for
// a binary file; throws on one whose size does not match its count.
bool is_binary_stl(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  char header[84] = {};
  in.read(header, 84);
  const std::string start(header, std::min<std::streamsize>(in.gcount(), 84));
  const bool looks_ascii = start.rfind("solid", 0) == 0 && start.find('\0') == std::string::npos;
  if (size < 84) {
    CODT_VERIFY(looks_ascii, path << ": truncated binary STL (" << size << " bytes, less than the 84-byte header)");
    return false;
  }
  std::uint32_t count = 0;
  std::memcpy(&count, header + 80, 4);
  const std::uintmax_t expected = 84 + 50 * static_cast<std::uintmax_t>(count);
  if (expected == size) return true;
  CODT_VERIFY(looks_ascii, path << ": truncated binary STL: the header announces " << count << " triangles ("
                                << expected << " bytes) but the file has " << size << " bytes");
  return false;
}

// After a failed parse of a text file, name a non-finite token if there is one (streams reject "nan").
void verify_no_nonfinite_token(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    std::string w;
    while (words >> w) {
      std::string l = w;
      std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return std::tolower(c); });
      if (l.rfind("nan", 0) == 0 || l.rfind("inf", 0) == 0 || l.rfind("-inf", 0) == 0 || l.rfind("-nan", 0) == 0)
        CODT_VERIFY(false, path << ":" << number << ": non-finite coordinate '" << w << "'");
    }
  }
}

// After a failed parse of an OFF file, name a face that indexes a missing vertex if there is one
// (CGAL's reader rejects such files without saying why).
void verify_off_indices(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  auto next = [&]() -> bool {
    while (in >> word) {
      if (word[0] != '#') return true;
      std::getline(in, word);
    }
    return false;
  };
  long nv = 0, nf = 0;
  if (!next() || word.find("OFF") == std::string::npos || !next()) return;
  try {
    nv = std::stol(word);
    if (!next()) return;
    nf = std::stol(word);
    if (!next()) return;  // edge count
    for (long k = 0; k < 3 * nv; ++k)
      if (!next()) return;
    for (long f = 0; f < nf; ++f) {
      if (!next()) return;
      const long n = std::stol(word);
      for (long k = 0; k < n; ++k) {
        if (!next()) return;
        const long id = std::stol(word);
        CODT_VERIFY(id >= 0 && id < nv, path << ": face " << f << " names vertex " << id << " but there are only " << nv << " vertices");
      }
    }
  } catch (const std::logic_error&) {  // a token that is not a number: the generic message stands
  }
}

void read_soup(const std::string& path, std::vector<Point3>& points, std::vector<Polygon>& polygons) {
  CODT_VERIFY(std::filesystem::exists(path), path << ": no such file");
  CODT_VERIFY(std::filesystem::is_regular_file(path), path << ": not a regular file");
  const std::string ext = lower_extension(path);
  CODT_VERIFY(ext == ".stl" || ext == ".off" || ext == ".obj" || ext == ".ply",
              path << ": unknown extension '" << ext << "' (expected .stl, .off, .obj or .ply)");
  const std::uintmax_t size = std::filesystem::file_size(path);
  CODT_VERIFY(size > 0, path << ": the file is empty");
  if (ext == ".stl") is_binary_stl(path, size);
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok) {
    if (ext != ".stl" || !is_binary_stl(path, size)) verify_no_nonfinite_token(path);
    if (ext == ".off") verify_off_indices(path);
    CODT_VERIFY(false, path << ": cannot read it as " << ext.substr(1) << " (not a valid surface file)");
  }
  CODT_VERIFY(!points.empty() && !polygons.empty(), path << ": no faces in the file");
  for (size_t v = 0; v < points.size(); ++v)
    CODT_VERIFY(std::isfinite(points[v].x()) && std::isfinite(points[v].y()) && std::isfinite(points[v].z()),
                path << ": vertex " << v << " has a non-finite coordinate " << format_point(points[v]));
  for (size_t f = 0; f < polygons.size(); ++f) {
    CODT_VERIFY(polygons[f].size() >= 3, path << ": face " << f << " has " << polygons[f].size() << " vertices");
    for (std::size_t id : polygons[f])
      CODT_VERIFY(id < points.size(), path << ": face " << f << " names vertex " << id << " but there are only "
                                           << points.size() << " vertices");
  }
}

// Fan triangulation of polygons with more than three vertices (OBJ and OFF allow them).
std::vector<Polygon> triangulate(const std::vector<Polygon>& polygons) {
  std::vector<Polygon> triangles;
  for (const Polygon& p : polygons)
    for (size_t k = 1; k + 1 < p.size(); ++k) triangles.push_back({p[0], p[k], p[k + 1]});
  return triangles;
}

SurfaceDiagnosis diagnose_soup(const std::vector<Point3>& points, const std::vector<Polygon>& triangles,
                               double diagonal) {
  SurfaceDiagnosis d;
  d.vertices = static_cast<int>(points.size());
  d.faces = static_cast<int>(triangles.size());
  auto problem = [&](const std::string& line) {
    if (d.first_problem.empty()) d.first_problem = line;
  };
  std::map<std::pair<std::size_t, std::size_t>, int> edge_faces;
  for (size_t f = 0; f < triangles.size(); ++f) {
    const Polygon& t = triangles[f];
    const double area = std::sqrt(CGAL::squared_area(points[t[0]], points[t[1]], points[t[2]]));
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || area <= 1e-14 * diagonal * diagonal) {
      ++d.degenerate_faces;
      problem("degenerate face " + std::to_string(f) + " (zero area) at " + format_point(points[t[0]]));
    }
    for (int k = 0; k < 3; ++k) {
      std::size_t a = t[k], b = t[(k + 1) % 3];
      ++edge_faces[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (const auto& [edge, count] : edge_faces) {
    if (count == 1) {
      ++d.boundary_edges;
      problem("open surface: the edge " + format_point(points[edge.first]) + " - " + format_point(points[edge.second]) +
              " has a single face (close the surface)");
    } else if (count > 2) {
      ++d.nonmanifold_edges;
      problem("non-manifold edge " + format_point(points[edge.first]) + " - " + format_point(points[edge.second]) +
              " shared by " + std::to_string(count) + " faces");
    }
  }
  // Vertices whose faces do not make one fan.
  std::vector<int> ids;
  for (const Polygon& t : triangles) ids.insert(ids.end(), {static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
  for (int v : mesh::pinched_vertices(ids)) {
    ++d.nonmanifold_vertices;
    problem("non-manifold vertex " + format_point(points[v]) + ": its faces make more than one fan (parts of the surface touch at a point)");
  }
  return d;
}

BoundingBox soup_box(const std::vector<Point3>& points) {
  BoundingBox box;
  for (int r = 0; r < 3; ++r) box.min[r] = box.max[r] = points[0][r];
  for (const Point3& p : points)
    for (int r = 0; r < 3; ++r) {
      box.min[r] = std::min(box.min[r], p[r]);
      box.max[r] = std::max(box.max[r], p[r]);
    }
  return box;
}

}  // namespace

SurfaceDomain::SurfaceDomain(const std::string& path, bool allow_invalid) : impl_(std::make_unique<Impl>()), path_(path) {
  std::vector<Point3> points;
  std::vector<Polygon> polygons;
  read_soup(path, points, polygons);
  PMP::merge_duplicate_points_in_polygon_soup(points, polygons);
  // Vertices no face names (an OFF's spare points) are not part of the surface: they would stay
  // isolated vertices of the mesh, on which CGAL's orientation of the volume fails.
  const auto unused = PMP::remove_isolated_points_in_polygon_soup(points, polygons);
  std::vector<Polygon> triangles = triangulate(polygons);
  box_ = soup_box(points);
  diagnosis_ = diagnose_soup(points, triangles, box_.diagonal());
  diagnosis_.unused_vertices = static_cast<int>(unused);
  if (diagnosis_.first_problem.empty()) {
    PMP::orient_polygon_soup(points, triangles);
    PMP::polygon_soup_to_polygon_mesh(points, triangles, impl_->mesh);
    std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
    PMP::self_intersections(impl_->mesh, std::back_inserter(pairs));
    diagnosis_.self_intersections = static_cast<int>(pairs.size());
    if (!pairs.empty()) {
      const Point3 where = impl_->mesh.point(impl_->mesh.target(impl_->mesh.halfedge(pairs.front().first)));
      diagnosis_.first_problem = "self-intersecting surface: " + std::to_string(pairs.size()) +
                                 " pairs of faces intersect, e.g. near " + format_point(where);
    }
  }
  if (diagnosis_.first_problem.empty()) {
    PMP::orient_to_bound_a_volume(impl_->mesh);
    const double volume = PMP::volume(impl_->mesh);
    if (!(volume > 1e-12 * std::pow(box_.diagonal(), 3)))
      diagnosis_.first_problem = "the surface encloses no volume (volume " + std::to_string(volume) + ")";
  }
  if (!diagnosis_.first_problem.empty()) {
    CODT_VERIFY(allow_invalid, path << ": " << diagnosis_.first_problem);
    return;
  }
  const Mesh& mesh = impl_->mesh;
  boundary_.dim = 3;
  for (auto v : mesh.vertices())
    for (int r = 0; r < 3; ++r) boundary_.vertices.push_back(mesh.point(v)[r]);
  for (auto f : mesh.faces())
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) boundary_.cells.push_back(static_cast<int>(v));
  impl_->tree = std::make_unique<BoundaryTree>(boundary_);
  impl_->side = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, Kernel>>(mesh);
  (*impl_->side)(Point3(box_.min[0], box_.min[1], box_.min[2]));  // builds its tree now, on this thread
}

SurfaceDomain::~SurfaceDomain() = default;

bool SurfaceDomain::inside(const double* x) const {
  CODT_VERIFY(valid(), path_ << ": " << diagnosis_.first_problem);
  return (*impl_->side)(Point3(x[0], x[1], x[2])) == CGAL::ON_BOUNDED_SIDE;
}

BoundaryProjection SurfaceDomain::project(const double* x) const {
  CODT_VERIFY(valid(), path_ << ": " << diagnosis_.first_problem);
  return impl_->tree->project(x, inside(x), 1e-9 * box_.diagonal());
}

Point SurfaceDomain::closest_point(const double* x) const {
  CODT_VERIFY(valid(), path_ << ": " << diagnosis_.first_problem);
  return impl_->tree->closest(x).point;
}

std::vector<double> SurfaceDomain::boundary_samples(int n, unsigned seed) const {
  return sample_boundary_mesh(boundary_, n, seed);
}

double SurfaceDomain::volume() const { return valid() ? PMP::volume(impl_->mesh) : 0.0; }

double SurfaceDomain::boundary_measure() const { return valid() ? PMP::area(impl_->mesh) : 0.0; }

SharpFeatures SurfaceDomain::sharp_features(double angle_deg) const {
  SharpFeatures features;
  if (!valid()) return features;
  const Mesh& mesh = impl_->mesh;
  std::map<Mesh::Edge_index, bool> sharp_edges;
  auto sharp = boost::make_assoc_property_map(sharp_edges);
  for (auto e : mesh.edges()) sharp_edges[e] = false;
  PMP::detect_sharp_edges(mesh, angle_deg, sharp);
  std::vector<int> crease_degree(mesh.number_of_vertices(), 0);
  for (auto e : mesh.edges()) {
    if (!get(sharp, e)) continue;
    const auto a = mesh.vertex(e, 0), b = mesh.vertex(e, 1);
    ++crease_degree[a];
    ++crease_degree[b];
    std::array<Point, 2> edge;
    for (int r = 0; r < 3; ++r) edge[0][r] = mesh.point(a)[r], edge[1][r] = mesh.point(b)[r];
    features.crease_edges.push_back(edge);
  }
  for (auto v : mesh.vertices())
    if (crease_degree[v] != 0 && crease_degree[v] != 2) features.corners.push_back({mesh.point(v)[0], mesh.point(v)[1], mesh.point(v)[2]});
  return features;
}

int SurfaceDomain::boundary_components() const {
  if (!valid()) return 0;
  std::map<Mesh::Face_index, std::size_t> component;
  return static_cast<int>(PMP::connected_components(impl_->mesh, boost::make_assoc_property_map(component)));
}

}  // namespace codt::domain
