#include "io/msh_reader.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "bezier/lagrange.hpp"
#include "core/verify.hpp"
#include "io/node_orderings.hpp"

namespace codt::io {
namespace {

struct RawElement {
  int type = 0;
  std::vector<long> nodes;
};

struct RawMesh {
  std::map<long, std::array<double, 3>> nodes;
  std::vector<RawElement> elements;
};

// Reads the next token as T or fails naming the section.
template <typename T>
T next(std::istream& in, const std::string& path, const char* what) {
  T value;
  CODT_VERIFY(static_cast<bool>(in >> value), path << ": cannot read " << what << " (truncated or not an ASCII MSH file)");
  return value;
}

int nodes_of_type(int type) {
  int dim = 0, order = 0;
  if (gmsh_simplex_type(type, &dim, &order)) return bezier::simplex_point_count(dim, order);
  static const std::map<int, int> others = {{15, 1}, {3, 4}, {5, 8}, {6, 6}, {7, 5}, {10, 9}, {12, 27}, {13, 18}, {14, 14},
                                            {16, 8}, {17, 20}, {18, 15}, {19, 13}, {20, 9}, {22, 12}, {24, 15}};
  const auto it = others.find(type);
  return it == others.end() ? -1 : it->second;
}

// A 4.1 $Nodes / $Elements section opens with its block count, then the total count and the tag
// range (not needed: every block says its own size).
long section_blocks(std::istream& in, const std::string& path, const char* blocks, const char* total, const char* tags) {
  const long count = next<long>(in, path, blocks);
  next<long>(in, path, total), next<long>(in, path, tags), next<long>(in, path, tags);
  return count;
}

// A 4.1 block header: entity dimension and tag (not needed), then the block's kind (parametric flag
// for nodes, element type for elements) and its size.
std::pair<int, long> block_header(std::istream& in, const std::string& path, const char* entity, const char* kind, const char* size) {
  next<int>(in, path, entity), next<int>(in, path, entity);
  const int k = next<int>(in, path, kind);
  return {k, next<long>(in, path, size)};
}

void read_v41(std::istream& in, const std::string& path, RawMesh& raw, const std::string& section) {
  if (section == "$Nodes") {
    const long blocks = section_blocks(in, path, "the node block count", "the node count", "the node tags");
    for (long b = 0; b < blocks; ++b) {
      const auto [parametric, count] = block_header(in, path, "a node block", "a node block", "a node block size");
      std::vector<long> tags(count);
      for (long& t : tags) t = next<long>(in, path, "a node tag");
      for (long t : tags) {
        std::array<double, 3> x;
        for (double& c : x) c = next<double>(in, path, "node coordinates");
        for (int p = 0; p < parametric; ++p) next<double>(in, path, "parametric coordinates");
        raw.nodes[t] = x;
      }
    }
  } else if (section == "$Elements") {
    const long blocks = section_blocks(in, path, "the element block count", "the element count", "the element tags");
    for (long b = 0; b < blocks; ++b) {
      const auto [type, count] = block_header(in, path, "an element block", "an element type", "an element block size");
      const int per = nodes_of_type(type);
      CODT_VERIFY(per > 0, path << ": element type " << type << " is not supported");
      for (long e = 0; e < count; ++e) {
        next<long>(in, path, "an element tag");
        RawElement element{type, std::vector<long>(per)};
        for (long& v : element.nodes) v = next<long>(in, path, "element nodes");
        raw.elements.push_back(std::move(element));
      }
    }
  }
}

void read_v22(std::istream& in, const std::string& path, RawMesh& raw, const std::string& section) {
  if (section == "$Nodes") {
    const long count = next<long>(in, path, "the node count");
    for (long k = 0; k < count; ++k) {
      const long tag = next<long>(in, path, "a node tag");
      std::array<double, 3> x;
      for (double& c : x) c = next<double>(in, path, "node coordinates");
      raw.nodes[tag] = x;
    }
  } else if (section == "$Elements") {
    const long count = next<long>(in, path, "the element count");
    for (long k = 0; k < count; ++k) {
      next<long>(in, path, "an element tag");
      const int type = next<int>(in, path, "an element type");
      const int ntags = next<int>(in, path, "the element tag count");
      for (int t = 0; t < ntags; ++t) next<long>(in, path, "element tags");
      const int per = nodes_of_type(type);
      CODT_VERIFY(per > 0, path << ": element type " << type << " is not supported");
      RawElement element{type, std::vector<long>(per)};
      for (long& v : element.nodes) v = next<long>(in, path, "element nodes");
      raw.elements.push_back(std::move(element));
    }
  }
}

RawMesh read_raw(const std::string& path) {
  std::ifstream in(path);
  CODT_VERIFY(in, path << ": cannot open the mesh");
  std::string token;
  CODT_VERIFY(in >> token && token == "$MeshFormat", path << ": not a Gmsh MSH file (no $MeshFormat)");
  const std::string version = next<std::string>(in, path, "the format version");
  const int binary = next<int>(in, path, "the file type");
  next<int>(in, path, "the data size");
  CODT_VERIFY(version == "4.1" || version == "2.2", path << ": MSH version " << version << " is not supported (4.1 or 2.2)");
  CODT_VERIFY(binary == 0, path << ": binary MSH is not supported; save the mesh as ASCII (gmsh -save_all -format msh41)");
  RawMesh raw;
  while (in >> token) {
    if (token.size() < 2 || token[0] != '$' || token.rfind("$End", 0) == 0) continue;
    if (token == "$Nodes" || token == "$Elements") {
      (version == "4.1" ? read_v41 : read_v22)(in, path, raw, token);
    } else {  // skip any other section
      const std::string end = "$End" + token.substr(1);
      std::string line;
      while (in >> line && line != end) {}
    }
  }
  return raw;
}

}  // namespace

mesh::BezierMesh read_msh(const std::string& path) {
  const RawMesh raw = read_raw(path);
  int dim = 0, order = 0;
  for (const RawElement& e : raw.elements) {
    int d = 0, n = 0;
    if (gmsh_simplex_type(e.type, &d, &n) && d >= 2 && d > dim) dim = d, order = n;
  }
  CODT_VERIFY(dim >= 2, path << ": no triangles or tetrahedra (complete simplices of order 1-5)");
  std::map<long, int> index;  // node tag -> control point id, in order of first use
  mesh::BezierMesh mesh;
  mesh.dim = dim;
  mesh.order = order;
  const bezier::MultiIndexSet set(dim, order);
  const std::vector<bezier::MultiIndex> gmsh_order = gmsh_node_order(dim, order);
  std::vector<int> local(set.size());
  for (size_t k = 0; k < gmsh_order.size(); ++k) local[k] = set.index_of(gmsh_order[k]);
  std::vector<std::array<double, 3>> points;
  for (const RawElement& e : raw.elements) {
    int d = 0, n = 0;
    if (!gmsh_simplex_type(e.type, &d, &n) || d != dim) continue;
    CODT_VERIFY(n == order, path << ": elements of orders " << order << " and " << n << " are mixed");
    std::vector<int> row(set.size());
    for (size_t k = 0; k < e.nodes.size(); ++k) {
      const auto node = raw.nodes.find(e.nodes[k]);
      CODT_VERIFY(node != raw.nodes.end(), path << ": an element names node " << e.nodes[k] << ", which is not in $Nodes");
      CODT_VERIFY(dim == 3 || std::abs(node->second[2]) < 1e-300 + 1e-12 * (std::abs(node->second[0]) + std::abs(node->second[1]) + 1.0),
                  path << ": a triangle mesh must lie in the plane z = 0 (node " << e.nodes[k] << ")");
      const auto [it, fresh] = index.try_emplace(e.nodes[k], static_cast<int>(points.size()));
      if (fresh) points.push_back(node->second);
      row[local[k]] = it->second;
    }
    mesh.elements.insert(mesh.elements.end(), row.begin(), row.end());
  }
  // Control points: the Lagrange-to-Bézier solve per element, written to the shared slots.
  mesh.control_points.assign(points.size() * dim, 0.0);
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const int* row = &mesh.elements[static_cast<size_t>(e) * set.size()];
    std::vector<double> nodes(static_cast<size_t>(set.size()) * dim);
    for (int a = 0; a < set.size(); ++a)
      for (int r = 0; r < dim; ++r) nodes[a * dim + r] = points[row[a]][r];
    const std::vector<double> ctrl = bezier::lagrange_to_bezier(set, nodes, dim);
    for (int a = 0; a < set.size(); ++a)
      for (int r = 0; r < dim; ++r) mesh.control_points[row[a] * dim + r] = ctrl[a * dim + r];
  }
  return mesh;
}

}  // namespace codt::io
