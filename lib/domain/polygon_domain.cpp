#include "domain/polygon_domain.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/verify.hpp"

namespace codt::domain {
namespace {

std::vector<Loop> read_loops(const std::string& path) {
  CODT_VERIFY(std::filesystem::exists(path), path << ": no such file");
  std::ifstream in(path);
  CODT_VERIFY(in, path << ": cannot open the file");
  std::vector<Loop> loops(1);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos) {
      if (!loops.back().empty()) loops.emplace_back();
      continue;
    }
    if (line[start] == '#') continue;
    std::istringstream words(line);
    std::string xs, ys, extra;
    words >> xs >> ys;
    char* end = nullptr;
    const double x = std::strtod(xs.c_str(), &end);
    const bool x_ok = !xs.empty() && *end == '\0';
    const double y = std::strtod(ys.c_str(), &end);
    const bool y_ok = !ys.empty() && *end == '\0';
    CODT_VERIFY(x_ok && y_ok && !(words >> extra), path << ":" << number << ": expected two numbers \"x y\", got \"" << line << "\"");
    CODT_VERIFY(std::isfinite(x) && std::isfinite(y), path << ":" << number << ": non-finite coordinate in \"" << line << "\"");
    loops.back().push_back({x, y});
  }
  if (loops.back().empty()) loops.pop_back();
  CODT_VERIFY(!loops.empty(), path << ": no vertices in the file");
  for (size_t l = 0; l < loops.size(); ++l)
    CODT_VERIFY(loops[l].size() >= 3, path << ": loop " << l + 1 << " has " << loops[l].size() << " vertices (at least 3 needed)");
  return loops;
}

double signed_area(const Loop& loop) {
  double a = 0.0;
  for (size_t k = 0; k < loop.size(); ++k) {
    const auto& p = loop[k];
    const auto& q = loop[(k + 1) % loop.size()];
    a += 0.5 * (p[0] * q[1] - p[1] * q[0]);
  }
  return a;
}

// Crossing-number test of a point against one loop.
bool inside_loop(const Loop& loop, double x, double y) {
  bool in = false;
  for (size_t k = 0, j = loop.size() - 1; k < loop.size(); j = k++) {
    const auto& a = loop[k];
    const auto& b = loop[j];
    if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0]) in = !in;
  }
  return in;
}

double orient(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

// Proper or touching intersection of segments ab and cd that share no endpoint.
bool segments_intersect(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c,
                        const std::array<double, 2>& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  return ((o1 > 0) != (o2 > 0) || o1 == 0 || o2 == 0) && ((o3 > 0) != (o4 > 0) || o3 == 0 || o4 == 0) &&
         std::max(std::min(a[0], b[0]), std::min(c[0], d[0])) <= std::min(std::max(a[0], b[0]), std::max(c[0], d[0])) &&
         std::max(std::min(a[1], b[1]), std::min(c[1], d[1])) <= std::min(std::max(a[1], b[1]), std::max(c[1], d[1]));
}

void verify_simple(const std::string& path, const std::vector<Loop>& loops) {
  struct Seg {
    std::array<double, 2> a, b;
    int loop, index;
  };
  std::vector<Seg> segs;
  for (int l = 0; l < static_cast<int>(loops.size()); ++l)
    for (int k = 0; k < static_cast<int>(loops[l].size()); ++k)
      segs.push_back({loops[l][k], loops[l][(k + 1) % loops[l].size()], l, k});
  std::sort(segs.begin(), segs.end(), [](const Seg& s, const Seg& t) { return std::min(s.a[0], s.b[0]) < std::min(t.a[0], t.b[0]); });
  for (size_t i = 0; i < segs.size(); ++i) {
    const double right = std::max(segs[i].a[0], segs[i].b[0]);
    for (size_t j = i + 1; j < segs.size() && std::min(segs[j].a[0], segs[j].b[0]) <= right; ++j) {
      const Seg &s = segs[i], &t = segs[j];
      const int n = static_cast<int>(loops[s.loop].size());
      const bool adjacent = s.loop == t.loop && ((s.index + 1) % n == t.index || (t.index + 1) % n == s.index);
      if (adjacent) continue;
      CODT_VERIFY(!segments_intersect(s.a, s.b, t.a, t.b),
                  path << ": the boundary crosses itself: segment " << s.index + 1 << " of loop " << s.loop + 1 << " meets segment "
                       << t.index + 1 << " of loop " << t.loop + 1 << " near (" << s.a[0] << ", " << s.a[1] << ")");
    }
  }
}

}  // namespace

PolygonDomain::PolygonDomain(const std::string& path) : path_(path) {
  std::vector<Loop> loops = read_loops(path);
  verify_simple(path, loops);
  boundary_.dim = 2;
  box_.min = {loops[0][0][0], loops[0][0][1], 0};
  box_.max = box_.min;
  for (size_t l = 0; l < loops.size(); ++l) {
    CODT_VERIFY(std::abs(signed_area(loops[l])) > 0, path << ": loop " << l + 1 << " encloses no area");
    int depth = 0;  // loops containing this one: even depth bounds material, odd depth a hole
    for (size_t m = 0; m < loops.size(); ++m) depth += m != l && inside_loop(loops[m], loops[l][0][0], loops[l][0][1]);
    const bool counter_clockwise = depth % 2 == 0;
    if ((signed_area(loops[l]) > 0) != counter_clockwise) std::reverse(loops[l].begin(), loops[l].end());
    const int first = static_cast<int>(boundary_.vertices.size()) / 2;
    const int n = static_cast<int>(loops[l].size());
    for (int k = 0; k < n; ++k) {
      for (int r = 0; r < 2; ++r) {
        boundary_.vertices.push_back(loops[l][k][r]);
        box_.min[r] = std::min(box_.min[r], loops[l][k][r]);
        box_.max[r] = std::max(box_.max[r], loops[l][k][r]);
      }
      boundary_.cells.push_back(first + k);
      boundary_.cells.push_back(first + (k + 1) % n);
    }
  }
  CODT_VERIFY(volume() > 0, path << ": the loops enclose no area");
  loops_ = std::move(loops);
  tree_ = std::make_unique<BoundaryTree>(boundary_);
}

bool PolygonDomain::inside(const double* x) const {
  bool in = false;  // inside an odd number of loops
  for (const Loop& loop : loops_) in ^= inside_loop(loop, x[0], x[1]);
  return in;
}

BoundaryProjection PolygonDomain::project(const double* x) const { return tree_->project(x, inside(x), 1e-9 * box_.diagonal()); }

Point PolygonDomain::closest_point(const double* x) const { return tree_->closest(x).point; }

std::vector<double> PolygonDomain::boundary_samples(int n, unsigned seed) const { return sample_boundary_mesh(boundary_, n, seed); }

SharpFeatures PolygonDomain::sharp_features(double angle_deg) const {
  SharpFeatures features;
  const double limit = std::cos(angle_deg * M_PI / 180.0);
  const auto& v = boundary_.vertices;
  const int ncells = static_cast<int>(boundary_.cells.size()) / 2;
  // Cells of a loop are consecutive and cell c ends where cell c+1 starts (or wraps to the loop's first).
  for (int c = 0; c < ncells; ++c) {
    int next = c + 1;
    if (next == ncells || boundary_.cells[2 * next] != boundary_.cells[2 * c + 1]) {
      next = c;
      while (next > 0 && boundary_.cells[2 * (next - 1) + 1] == boundary_.cells[2 * next]) --next;
    }
    const double* a = &v[boundary_.cells[2 * c] * 2];
    const double* b = &v[boundary_.cells[2 * c + 1] * 2];
    const double* d = &v[boundary_.cells[2 * next + 1] * 2];
    const double u[2] = {b[0] - a[0], b[1] - a[1]}, w[2] = {d[0] - b[0], d[1] - b[1]};
    const double cosine = (u[0] * w[0] + u[1] * w[1]) / (std::hypot(u[0], u[1]) * std::hypot(w[0], w[1]));
    if (cosine < limit) features.corners.push_back({b[0], b[1], 0.0});
  }
  return features;
}

}  // namespace codt::domain
