#include "optimize/mesher.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "core/verify.hpp"
#include "cubature/cubature_rule.hpp"
#include "energy/mesh_energy.hpp"
#include "mesh/bezier_mesh.hpp"
#include "optimize/boundary_forces.hpp"
#include "optimize/lbfgs.hpp"
#include "optimize/sliver_perturbation.hpp"

namespace codt::optimize {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double dot(const std::vector<double>& a, const std::vector<double>& b) { return std::inner_product(a.begin(), a.end(), b.begin(), 0.0); }

// h_scale · shape(x): the sizing the energy and the forces see.
class ScaledSizing : public sizing::SizingField {
 public:
  ScaledSizing(const sizing::SizingField* shape, double scale, int dim) : shape_(shape), scale_(scale), dim_(dim) {}
  double value_and_gradient(const double* x, double* grad) const override {
    const double h = shape_->value_and_gradient(x, grad);
    for (int r = 0; r < dim_; ++r) grad[r] *= scale_;
    return scale_ * h;
  }

 private:
  const sizing::SizingField* shape_;
  double scale_;
  int dim_;
};

// Restricts the Delaunay triangulation of the points. A vertex of no active simplex is moved onto the
// boundary (its closest point) once: in a thin part, a vertex on the surface brings back the simplices
// that cover it. If it is still unused, it is dropped (a few passes: each change alters the triangulation).
mesh::RestrictedDelaunay restrict_and_compact(const domain::Domain& domain, std::vector<double>& x, const mesh::RestrictionOptions& options) {
  const int d = domain.dimension();
  mesh::RestrictedDelaunay proxy;
  std::vector<char> relocated(x.size() / d, 0);
  for (int pass = 0; pass < 5; ++pass) {
    proxy = mesh::restricted_delaunay(d, x, domain, options);
    const int nv = static_cast<int>(x.size()) / d;
    std::vector<int> used(nv, 0);
    for (int v : proxy.simplices) used[v] = 1;
    if (std::all_of(used.begin(), used.end(), [](int u) { return u; })) break;
    std::vector<double> kept;
    std::vector<char> kept_relocated;
    for (int v = 0; v < nv; ++v) {
      if (!used[v] && relocated[v]) continue;
      if (!used[v]) std::copy_n(domain.project(&x[v * d]).point.begin(), d, &x[v * d]);
      kept.insert(kept.end(), &x[v * d], &x[(v + 1) * d]);
      kept_relocated.push_back(relocated[v] || !used[v]);
    }
    x = std::move(kept);
    relocated = std::move(kept_relocated);
  }
  CODT_VERIFY(!proxy.simplices.empty(), "no simplex of the initial Delaunay triangulation is inside the domain (too few vertices?)");
  return proxy;
}

mesh::BezierMesh linear_mesh(int d, const std::vector<double>& x, const mesh::RestrictedDelaunay& proxy) {
  return mesh::make_straight_bezier_mesh(d, 1, x, proxy.simplices);
}

// Everything that depends on the connectivity: rebuilt at each topology update.
struct Topology {
  mesh::RestrictedDelaunay proxy;
  std::unique_ptr<energy::MeshEnergy> energy;
  std::vector<double> domain_samples;
};

void rebuild(Topology& t, const domain::Domain& domain, std::vector<double>& x, const io::Schedule& schedule) {
  t.proxy = restrict_and_compact(domain, x, {schedule.peel_slivers, schedule.sharp_angle_deg});
  const int d = domain.dimension();
  t.energy = std::make_unique<energy::MeshEnergy>(linear_mesh(d, x, t.proxy), energy::make_element_basis(d, 1, 0));
  if (t.domain_samples.empty()) {  // drawn once: fresh samples at each update would jolt the fitting force
    const int nfaces = static_cast<int>(t.proxy.face_simplex.size());
    const int nsamples = std::max(16, static_cast<int>(schedule.domain_samples_per_face * nfaces));
    t.domain_samples = domain.boundary_samples(nsamples, schedule.seed + 1000);
  }
}

}  // namespace

std::string to_string(Termination t) {
  switch (t) {
    case Termination::converged: return "converged";
    case Termination::max_rounds: return "max rounds";
    default: return "cancelled";
  }
}

MeshResult run_mesher(const domain::Domain& domain, const sizing::SizingField* shape, const io::Schedule& schedule,
                      const std::function<void(const RoundRecord&)>& on_round, const std::atomic<bool>* cancel) {
  const int d = domain.dimension();
  const int threads = schedule.threads > 0 ? schedule.threads : omp_get_max_threads();
  omp_set_num_threads(threads);
  for (const io::StageSettings& stage : schedule.stages)
    CODT_VERIFY(stage.order == 1, "stage of order " << stage.order << ": curved (order >= 2) stages are not available yet; use order 1");
  const Clock::time_point start = Clock::now();
  MeshResult result;
  result.dim = d;
  result.threads = threads;
  std::vector<double> x = mesh::initial_points(domain, shape, schedule.vertices, schedule.seed, &result.h_scale);
  const ScaledSizing scaled(shape, result.h_scale, d);
  const sizing::SizingField* sizing = shape ? &scaled : nullptr;
  auto local_size = [&](const double* p) {
    double g[3];
    return sizing ? sizing->value_and_gradient(p, g) : result.h_scale;
  };
  Topology topology;
  rebuild(topology, domain, x, schedule);
  result.initial_s = seconds_since(start);
  const cubature::CubatureRule& face_rule = cubature::cubature_rule(d - 1, schedule.boundary_degree);
  Lbfgs lbfgs(schedule.lbfgs_history);
  const Clock::time_point optimize_start = Clock::now();
  long iterations = 0;
  double iteration_time = 0.0;

  // Energy gradient minus the boundary forces at x: the "gradient" of the geometry update (Sec. 3.7).
  BoundaryForceStats stats;
  auto total_gradient = [&](const std::vector<double>& p, double lambda, double* energy_value, std::vector<double>& force) {
    std::vector<double> g;
    *energy_value = topology.energy->energy_gradient(p, sizing, threads, g);
    force.assign(p.size(), 0.0);
    add_boundary_forces(domain, p, topology.proxy, topology.domain_samples, {lambda, sizing, &face_rule}, force, &stats);
    for (size_t k = 0; k < g.size(); ++k) g[k] -= force[k];
    return g;
  };

  int round_index = 0;
  for (size_t stage_index = 0; stage_index < schedule.stages.size() && result.termination != Termination::cancelled; ++stage_index) {
    const io::StageSettings& stage = schedule.stages[stage_index];
    int per_round = stage.iterations_per_round;
    double previous_energy = NAN;
    result.termination = Termination::max_rounds;
    for (int round = 0; round < stage.max_rounds; ++round, ++round_index) {
      const double lambda = stage.lambda_at(round);
      const std::vector<double> round_start = x;
      double e = 0.0;
      std::vector<double> force;
      std::vector<double> g = total_gradient(x, lambda, &e, force);
      for (int it = 0; it < per_round; ++it) {
        if (cancel && cancel->load()) {
          result.termination = Termination::cancelled;
          break;
        }
        const Clock::time_point t0 = Clock::now();
        std::vector<double> dir = lbfgs.direction(g);
        if (dot(dir, g) >= 0) {
          lbfgs.reset();
          dir = g;
          for (double& v : dir) v = -v;
        }
        // Cap the largest vertex move at max_move · h.
        double factor = 1.0;
        for (size_t v = 0; v < x.size() / d; ++v) {
          double m = 0.0;
          for (int r = 0; r < d; ++r) m += dir[v * d + r] * dir[v * d + r];
          m = std::sqrt(m);
          const double cap = schedule.max_move * local_size(&x[v * d]);
          if (m * factor > cap) factor = cap / m;
        }
        for (double& v : dir) v *= factor;
        // Backtracking on the merit E(x) - F·(x - x_k), the forces lagged at x_k: its gradient at x_k is g.
        const double slope = dot(g, dir);
        double alpha = 1.0;
        std::vector<double> trial(x.size());
        bool accepted = false;
        for (int halving = 0; halving < 12 && !accepted; ++halving, alpha *= 0.5) {
          for (size_t k = 0; k < x.size(); ++k) trial[k] = x[k] + alpha * dir[k];
          const double merit = topology.energy->energy(trial, sizing, threads) - alpha * dot(force, dir);
          accepted = merit <= e + 1e-4 * alpha * slope;
        }
        if (!accepted) {
          lbfgs.reset();
          continue;
        }
        double e_new = 0.0;
        std::vector<double> force_new;
        std::vector<double> g_new = total_gradient(trial, lambda, &e_new, force_new);
        std::vector<double> s(x.size()), y(x.size());
        for (size_t k = 0; k < x.size(); ++k) s[k] = trial[k] - x[k], y[k] = g_new[k] - g[k];
        lbfgs.update(s, y);
        x.swap(trial);
        g.swap(g_new);
        force.swap(force_new);
        e = e_new;
        ++iterations;
        iteration_time += seconds_since(t0);
      }
      // Largest move of the round relative to the local size.
      double max_move = 0.0;
      for (size_t v = 0; v < x.size() / d; ++v) {
        double m = 0.0;
        for (int r = 0; r < d; ++r) m += std::pow(x[v * d + r] - round_start[v * d + r], 2);
        max_move = std::max(max_move, std::sqrt(m) / local_size(&x[v * d]));
      }
      // Topology: is every proxy still Delaunay?
      const bool changed = mesh::delaunay_signature(d, x) != topology.proxy.delaunay;
      if (changed) {
        rebuild(topology, domain, x, schedule);
        lbfgs.reset();
        ++result.topology_updates;
      }
      RoundRecord record;
      record.stage = static_cast<int>(stage_index);
      record.order = stage.order;
      record.round = round;
      record.lambda = lambda;
      record.energy = e;
      record.max_move = max_move;
      record.topology_changes = changed ? 1 : 0;
      record.vertices = static_cast<int>(x.size()) / d;
      record.elements = static_cast<int>(topology.proxy.simplices.size()) / (d + 1);
      record.boundary_faces = static_cast<int>(topology.proxy.face_simplex.size());
      record.mean_gap = stats.mean_gap / result.h_scale;
      record.elapsed = seconds_since(start);
      result.rounds.push_back(record);
      result.energy_history.push_back(e);
      result.lambda_history.push_back(lambda);
      if (on_round) on_round(record);
      if (result.termination == Termination::cancelled) break;
      const double relative_change = std::isnan(previous_energy) ? INFINITY : std::abs(e - previous_energy) / std::abs(e);
      previous_energy = e;
      if (relative_change < stage.energy_tolerance) per_round = stage.late_iterations_per_round;  // near convergence
      if (!changed && max_move < stage.move_tolerance && round + 1 >= stage.ramp_rounds) {
        result.termination = Termination::converged;
        break;
      }
    }
    if (d == 3 && schedule.perturb_below_deg > 0 && result.termination != Termination::cancelled) {
      PerturbationSettings settings;
      settings.target_deg = schedule.perturb_below_deg;
      settings.seed = schedule.seed + 17 * static_cast<unsigned>(stage_index);
      settings.restriction = {schedule.peel_slivers, schedule.sharp_angle_deg};
      const PerturbationStats p = perturb_slivers(domain, x, topology.proxy, local_size, settings);
      result.perturbation_moves += p.moves;
      result.slivers_before_perturbation = p.slivers_before;
      result.slivers_after_perturbation = p.slivers_after;
      topology.energy = std::make_unique<energy::MeshEnergy>(linear_mesh(d, x, topology.proxy), energy::make_element_basis(d, 1, 0));
    }
  }
  result.vertices = std::move(x);
  result.proxy = std::move(topology.proxy);
  result.optimize_s = seconds_since(optimize_start);
  result.iteration_s = iterations > 0 ? iteration_time / iterations : 0.0;
  return result;
}

}  // namespace codt::optimize
