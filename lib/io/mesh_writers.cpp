#include "io/mesh_writers.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bezier/bernstein.hpp"
#include "bezier/lagrange.hpp"
#include "core/verify.hpp"
#include "io/node_orderings.hpp"

namespace codt::io {
namespace {

void bounds(const MeshOutput& m, double lo[3], double hi[3]) {
  for (int r = 0; r < 3; ++r) lo[r] = INFINITY, hi[r] = -INFINITY;
  for (size_t v = 0; v < m.vertices.size() / m.dim; ++v)
    for (int r = 0; r < 3; ++r) {
      const double c = r < m.dim ? m.vertices[v * m.dim + r] : 0.0;
      lo[r] = std::min(lo[r], c), hi[r] = std::max(hi[r], c);
    }
}

std::ostringstream precise() {
  std::ostringstream s;
  s.precision(17);
  return s;
}

// One node per control point (a lattice point has the key of its control point), at the map's value.
std::vector<double> lagrange_nodes(const mesh::BezierMesh& mesh) {
  const int d = mesh.dim;
  const bezier::MultiIndexSet set(d, mesh.order);
  std::vector<double> nodes(mesh.control_points.size());
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const int* row = &mesh.elements[static_cast<size_t>(e) * set.size()];
    const std::vector<double> values = bezier::bezier_to_lagrange(set, mesh::element_control_points(mesh, e), d);
    for (int a = 0; a < set.size(); ++a) std::copy_n(&values[a * d], d, &nodes[row[a] * d]);
  }
  return nodes;
}

}  // namespace

std::string msh_text(const MeshOutput& m) {
  const mesh::BezierMesh& mesh = m.bezier;
  const int d = m.dim, n = mesh.order;
  const size_t nt = mesh.num_elements(), nf = m.face_element.size();
  const bezier::MultiIndexSet set(d, n);
  const std::vector<double> nodes = lagrange_nodes(mesh);
  const size_t nn = nodes.size() / d;
  double lo[3], hi[3];
  bounds(m, lo, hi);
  std::ostringstream s = precise();
  s << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  s << "$PhysicalNames\n2\n" << d - 1 << " 2 \"boundary\"\n" << d << " 1 \"domain\"\n$EndPhysicalNames\n";
  const std::string box = std::to_string(lo[0]) + " " + std::to_string(lo[1]) + " " + std::to_string(lo[2]) + " " + std::to_string(hi[0]) +
                          " " + std::to_string(hi[1]) + " " + std::to_string(hi[2]);
  s << "$Entities\n" << (d == 3 ? "0 0 1 1\n" : "0 1 1 0\n");
  s << "1 " << box << " 1 2 0\n";   // the boundary entity (dimension d-1), physical 2
  s << "1 " << box << " 1 1 1 1\n";  // the domain entity (dimension d), physical 1, bounded by entity 1
  s << "$EndEntities\n";
  s << "$Nodes\n1 " << nn << " 1 " << nn << "\n" << d << " 1 0 " << nn << "\n";
  for (size_t v = 0; v < nn; ++v) s << v + 1 << "\n";
  for (size_t v = 0; v < nn; ++v) s << nodes[v * d] << " " << nodes[v * d + 1] << " " << (d == 3 ? nodes[v * d + 2] : 0.0) << "\n";
  s << "$EndNodes\n";
  s << "$Elements\n2 " << nf + nt << " 1 " << nf + nt << "\n";
  const bezier::MultiIndexSet face_set(d - 1, n);
  s << d - 1 << " 1 " << gmsh_element_type(d - 1, n) << " " << nf << "\n";
  const std::vector<bezier::MultiIndex> face_order = gmsh_node_order(d - 1, n);
  for (size_t f = 0; f < nf; ++f) {
    const std::vector<int> ids = mesh::face_control_points(mesh, m.face_element[f], &m.boundary_faces[f * d]);
    s << f + 1;
    for (const bezier::MultiIndex& i : face_order) s << " " << ids[face_set.index_of(i)] + 1;
    s << "\n";
  }
  s << d << " 1 " << gmsh_element_type(d, n) << " " << nt << "\n";
  const std::vector<bezier::MultiIndex> order = gmsh_node_order(d, n);
  for (size_t t = 0; t < nt; ++t) {
    s << nf + t + 1;
    for (const bezier::MultiIndex& i : order) s << " " << mesh.elements[t * set.size() + set.index_of(i)] + 1;
    s << "\n";
  }
  s << "$EndElements\n";
  return s.str();
}

std::string vtu_text(const MeshOutput& m, bool lagrange) {
  const mesh::BezierMesh& mesh = m.bezier;
  const int d = m.dim, n = mesh.order;
  const bezier::MultiIndexSet set(d, n);
  const size_t nt = mesh.num_elements();
  // Points: the control points (Bézier cells) or the map at the lattice points (Lagrange cells).
  const std::vector<double> points = lagrange ? lagrange_nodes(mesh) : mesh.control_points;
  const size_t np = points.size() / d;
  std::vector<int> boundary(np, 0);
  for (size_t f = 0; f < m.face_element.size(); ++f)
    for (int id : mesh::face_control_points(mesh, m.face_element[f], &m.boundary_faces[f * d])) boundary[id] = 1;
  std::ostringstream s = precise();
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << np << "\" NumberOfCells=\"" << nt << "\">\n";
  s << "<PointData>\n<DataArray type=\"Int32\" Name=\"boundary\" format=\"ascii\">\n";
  for (int b : boundary) s << b << "\n";
  s << "</DataArray>\n</PointData>\n<CellData>\n<DataArray type=\"Float64\" Name=\"scaled_jacobian\" format=\"ascii\">\n";
  for (double v : m.scaled_jacobian) s << v << "\n";
  s << "</DataArray>\n<DataArray type=\"Float64\" Name=\"sizing\" format=\"ascii\">\n";
  for (double v : m.sizing) s << v << "\n";
  s << "</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t v = 0; v < np; ++v) s << points[v * d] << " " << points[v * d + 1] << " " << (d == 3 ? points[v * d + 2] : 0.0) << "\n";
  s << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  const std::vector<bezier::MultiIndex> order = vtk_node_order(d, n);
  for (size_t t = 0; t < nt; ++t)
    for (size_t k = 0; k < order.size(); ++k) s << mesh.elements[t * set.size() + set.index_of(order[k])] << (k + 1 == order.size() ? "\n" : " ");
  s << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t t = 0; t < nt; ++t) s << (t + 1) * set.size() << "\n";
  s << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  // VTK_TETRA 10 / VTK_TRIANGLE 5; Bézier 78 / 76; Lagrange 71 / 69.
  const int type = n == 1 ? (d == 3 ? 10 : 5) : lagrange ? (d == 3 ? 71 : 69) : (d == 3 ? 78 : 76);
  for (size_t t = 0; t < nt; ++t) s << type << "\n";
  s << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return s.str();
}

std::string svg_text(const MeshOutput& m) {
  CODT_VERIFY(m.dim == 2, "an SVG picture is drawn for 2D meshes only");
  const mesh::BezierMesh& mesh = m.bezier;
  double lo[3], hi[3];
  bounds(m, lo, hi);
  const double width = 800.0, scale = width / std::max(hi[0] - lo[0], hi[1] - lo[1]), margin = 10.0;
  auto X = [&](double x) { return margin + (x - lo[0]) * scale; };
  auto Y = [&](double y) { return margin + (hi[1] - y) * scale; };
  // Curved edges are drawn as polylines of 4n segments, through the map at their points.
  const int segments = mesh.order == 1 ? 1 : 4 * mesh.order;
  const bezier::MultiIndexSet set(2, mesh.order), edge_set(1, mesh.order);
  auto point = [&](const bezier::MultiIndexSet& basis_set, const int* ids, const double* u) {
    std::vector<double> b(basis_set.size());
    bezier::bernstein_values(basis_set, u, b.data());  // Eq. (6)
    double x[2] = {0, 0};
    for (int a = 0; a < basis_set.size(); ++a)
      for (int r = 0; r < 2; ++r) x[r] += b[a] * mesh.control_points[ids[a] * 2 + r];
    return std::to_string(X(x[0])) + "," + std::to_string(Y(x[1]));
  };
  std::ostringstream s;
  s.precision(6);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << X(hi[0]) + margin << "\" height=\"" << Y(lo[1]) + margin << "\">\n";
  s << "<!-- codt: triangles filled by scaled Jacobian, red (0) to green (1) -->\n";
  for (int t = 0; t < mesh.num_elements(); ++t) {
    const double q = std::clamp(m.scaled_jacobian.empty() ? 1.0 : m.scaled_jacobian[t], 0.0, 1.0);
    s << "<polygon points=\"";
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < segments; ++j) {
        double u[3] = {0, 0, 0};
        u[k] = 1.0 - static_cast<double>(j) / segments, u[(k + 1) % 3] = static_cast<double>(j) / segments;
        s << point(set, &mesh.elements[static_cast<size_t>(t) * set.size()], u) << (k == 2 && j + 1 == segments ? "" : " ");
      }
    s << "\" fill=\"rgb(" << static_cast<int>(255 * (1 - q)) << "," << static_cast<int>(200 * q) << ",60)\" stroke=\"#333\" stroke-width=\"0.6\"/>\n";
  }
  for (size_t f = 0; f < m.face_element.size(); ++f) {
    const std::vector<int> ids = mesh::face_control_points(mesh, m.face_element[f], &m.boundary_faces[2 * f]);
    s << "<polyline points=\"";
    for (int j = 0; j <= segments; ++j) {
      const double u[2] = {1.0 - static_cast<double>(j) / segments, static_cast<double>(j) / segments};
      s << point(edge_set, ids.data(), u) << (j == segments ? "" : " ");
    }
    s << "\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n";
  }
  s << "</svg>\n";
  return s.str();
}

// Into a target that is not a regular file (/dev/null, /dev/stdout, a named pipe) the text is written
// straight: renaming a finished file over it would replace the device or pipe itself.
void write_into_special_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  CODT_VERIFY(out, path << ": cannot write into it");
  out << text;
  out.flush();
  CODT_VERIFY(out, path << ": writing failed");
}

void write_atomically(const std::string& path, const std::string& text) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) return write_into_special_file(path, text);
  // Through a link to a regular file: the file it names is replaced, the link kept.
  std::filesystem::path target(path);
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, error))) {
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
    if (!error) target = resolved;
  }
  const std::filesystem::path temporary = target.parent_path() / ("." + target.filename().string() + ".codt-" + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary);
    CODT_VERIFY(out, path << ": cannot write here (is the folder there and writable?)");
    out << text;
    out.close();
    if (!out) {
      std::remove(temporary.c_str());
      CODT_VERIFY(false, path << ": writing failed (disk full?)");
    }
  }
  std::filesystem::rename(temporary, target, error);
  if (error) {
    std::remove(temporary.c_str());
    CODT_VERIFY(false, path << ": cannot rename the finished file into place: " << error.message());
  }
}

}  // namespace codt::io
