#include "domain/implicit_domain.hpp"

#include <cmath>
#include <sstream>

#include "core/verify.hpp"
#include "domain/polygonize.hpp"

namespace codt::domain {
namespace {

std::string format_point(const Point& p, int dim) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p[0] << ", " << p[1];
  if (dim == 3) s << ", " << p[2];
  s << ")";
  return s.str();
}

double norm(const double* v, int d) {
  double s = 0.0;
  for (int r = 0; r < d; ++r) s += v[r] * v[r];
  return std::sqrt(s);
}

}  // namespace

ImplicitDomain::ImplicitDomain(const std::string& expression, const std::vector<double>& box, int cells) {
  CODT_VERIFY(box.size() == 4 || box.size() == 6,
              "--box: expected 4 numbers (x0,y0,x1,y1) for a 2D domain or 6 (x0,y0,z0,x1,y1,z1) for 3D, got " << box.size());
  dim_ = box.size() == 4 ? 2 : 3;
  for (int r = 0; r < dim_; ++r) {
    CODT_VERIFY(std::isfinite(box[r]) && std::isfinite(box[dim_ + r]), "--box: the numbers must be finite");
    CODT_VERIFY(box[r] < box[dim_ + r], "--box: min must be below max on every axis (axis " << "xyz"[r] << ": "
                                                                                           << box[r] << " >= " << box[dim_ + r] << ")");
    box_.min[r] = box[r];
    box_.max[r] = box[dim_ + r];
  }
  f_ = std::make_unique<Expression>(expression, dim_, "--implicit");
  const Polygonization p =
      polygonize([this](const double* x) { return (*f_)(x); }, dim_, box_, cells > 0 ? cells : (dim_ == 3 ? 64 : 400));
  CODT_VERIFY(!p.nonfinite, "--implicit: \"" << expression << "\" is not finite at " << format_point(p.nonfinite_point, dim_)
                                             << " (the domain is where it is < 0)");
  CODT_VERIFY(p.any_inside, "--implicit: \"" << expression << "\" is >= 0 everywhere in the box: the domain is empty");
  CODT_VERIFY(!p.touches_box, "--implicit: the domain reaches the box at " << format_point(p.touch_point, dim_)
                                                                           << ": enlarge the box so that it lies strictly inside");
  double longest = 0.0;
  for (int r = 0; r < dim_; ++r) longest = std::max(longest, box_.max[r] - box_.min[r]);
  grid_h_ = longest / (cells > 0 ? cells : (dim_ == 3 ? 64 : 400));
  boundary_ = p.mesh;
  const int nv = static_cast<int>(boundary_.vertices.size()) / dim_;
#pragma omp parallel for schedule(static)
  for (int v = 0; v < nv; ++v) newton_to_surface(&boundary_.vertices[v * dim_]);  // snap onto f = 0
  tree_ = std::make_unique<BoundaryTree>(boundary_);
  volume_ = boundary_mesh_enclosed_volume(boundary_);
  boundary_measure_ = boundary_mesh_measure(boundary_);
  components_ = count_boundary_components(boundary_);
}

std::string ImplicitDomain::description() const {
  std::ostringstream s;
  s << "implicit " << f_->text() << " < 0 in " << format_point(box_.min, dim_) << " - " << format_point(box_.max, dim_);
  return s.str();
}

bool ImplicitDomain::inside(const double* x) const {
  for (int r = 0; r < dim_; ++r)
    if (x[r] <= box_.min[r] || x[r] >= box_.max[r]) return false;
  return (*f_)(x) < 0;
}

void ImplicitDomain::gradient(const double* x, double* g) const { f_->gradient(x, 1e-6 * box_.diagonal(), g); }

bool ImplicitDomain::newton_to_surface(double* p) const {
  const double tolerance = 1e-12 * box_.diagonal();
  const double max_step = 2 * grid_h_;
  for (int it = 0; it < 50; ++it) {
    double g[3];
    const double fp = (*f_)(p);
    gradient(p, g);
    const double gn = norm(g, dim_);
    if (!(gn > 0) || !std::isfinite(fp)) return false;
    const double distance = fp / gn;  // first-order distance to f = 0
    if (std::abs(distance) <= tolerance) return true;
    const double step = std::max(-max_step, std::min(max_step, distance));
    for (int r = 0; r < dim_; ++r) p[r] -= step * g[r] / gn;
  }
  return false;
}

BoundaryProjection ImplicitDomain::project(const double* x) const {
  // Near the surface (within two grid cells by f's first-order distance) Newton starts at x itself;
  // farther away, at the closest point of the polygonization.
  double p[3] = {x[0], x[1], dim_ == 3 ? x[2] : 0.0};
  bool on_surface = false;
  {
    double g[3];
    gradient(x, g);
    const double gn = norm(g, dim_);
    if (gn > 0 && std::abs((*f_)(x)) / gn < 2 * grid_h_) on_surface = newton_to_surface(p);
  }
  if (!on_surface) {
    const BoundaryTree::Closest start = tree_->closest(x);
    for (int r = 0; r < 3; ++r) p[r] = start.point[r];
    on_surface = newton_to_surface(p);
    if (!on_surface) {  // bisection along the polygonization's normal, within two grid cells
      const Point n = tree_->cell_normal(start.cell);
      double lo[3], hi[3];
      for (int r = 0; r < dim_; ++r) lo[r] = start.point[r] - 2 * grid_h_ * n[r], hi[r] = start.point[r] + 2 * grid_h_ * n[r];
      if ((*f_)(lo) < 0 && (*f_)(hi) >= 0) {
        for (int it = 0; it < 80; ++it) {
          double mid[3];
          for (int r = 0; r < dim_; ++r) mid[r] = 0.5 * (lo[r] + hi[r]);
          double* side = (*f_)(mid) < 0 ? lo : hi;
          for (int r = 0; r < dim_; ++r) side[r] = mid[r];
        }
        for (int r = 0; r < dim_; ++r) p[r] = 0.5 * (lo[r] + hi[r]);
        on_surface = true;
      }
    }
  }
  CODT_VERIFY(on_surface, "--implicit: cannot project " << format_point({x[0], x[1], dim_ == 3 ? x[2] : 0}, dim_)
                                                        << " onto f = 0 (is the expression smooth there?)");
  // Tangential steps: at the closest point, x - p is parallel to ∇f(p). A step t (the tangential part of
  // x - p) moved onto the surface turns the normal by κ|t|; the Newton step is t / (1 + κ d), with κ the
  // normal curvature along t and d the signed distance of x along the normal.
  auto distance_to_x = [&](const double* q) {
    double s = 0.0;
    for (int r = 0; r < dim_; ++r) s += (x[r] - q[r]) * (x[r] - q[r]);
    return std::sqrt(s);
  };
  auto unit_normal = [&](const double* q, double* n) {
    gradient(q, n);
    const double l = norm(n, dim_);
    for (int r = 0; r < dim_; ++r) n[r] /= l;
  };
  // The tangential part of x - q at q, and x's signed distance along q's normal.
  auto tangential = [&](const double* q, double* t) {
    double n[3], along = 0.0;
    unit_normal(q, n);
    for (int r = 0; r < dim_; ++r) along += (x[r] - q[r]) * n[r];
    for (int r = 0; r < dim_; ++r) t[r] = (x[r] - q[r]) - along * n[r];
    return along;
  };
  for (int it = 0; it < 40; ++it) {
    double n[3], t[3];
    unit_normal(p, n);
    const double along = tangential(p, t);
    const double tn = norm(t, dim_);
    if (tn <= 1e-14 * box_.diagonal()) break;
    double q[3] = {p[0], p[1], p[2]}, nq[3];
    for (int r = 0; r < dim_; ++r) q[r] += t[r];
    double scale = 1.0;
    if (newton_to_surface(q)) {
      unit_normal(q, nq);
      double turn = 0.0, moved = 0.0;
      for (int r = 0; r < dim_; ++r) turn += (nq[r] - n[r]) * t[r] / tn, moved += (q[r] - p[r]) * (q[r] - p[r]);
      const double kappa = turn / std::sqrt(moved);
      const double denominator = 1.0 + kappa * along;
      if (denominator > 0.1) scale = 1.0 / denominator;
    }
    bool improved = false;
    for (int halving = 0; halving < 30 && !improved; ++halving, scale *= 0.5) {
      double c[3] = {p[0], p[1], p[2]};
      for (int r = 0; r < dim_; ++r) c[r] += scale * t[r];
      double tc[3];
      if (newton_to_surface(c) && (tangential(c, tc), norm(tc, dim_) < tn)) {
        for (int r = 0; r < dim_; ++r) p[r] = c[r];
        improved = true;
      }
    }
    if (!improved) break;
  }
  BoundaryProjection out;
  double g[3];
  gradient(p, g);
  const double gn = norm(g, dim_);
  for (int r = 0; r < dim_; ++r) {
    out.point[r] = p[r];
    out.normal[r] = g[r] / gn;  // f grows outwards
  }
  out.distance = distance_to_x(p);
  return out;
}

std::vector<double> ImplicitDomain::boundary_samples(int n, unsigned seed) const {
  std::vector<double> samples = sample_boundary_mesh(boundary_, n, seed);
#pragma omp parallel for schedule(static)
  for (int s = 0; s < n; ++s) newton_to_surface(&samples[s * dim_]);
  return samples;
}

}  // namespace codt::domain
