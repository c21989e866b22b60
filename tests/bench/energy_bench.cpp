// Micro-benchmark of the hot loop: E_CODT + gradient over all elements × cubature points, d = 3,
// orders 1–4, on a jittered, curved Kuhn box mesh of 10 368 tetrahedra; 1 thread and all threads.
// Counters: elements/s, cubature points/s, and GFLOP/s from codt_point_flops (the operations per
// cubature point counted in kernels/codt_point.h).
#include <benchmark/benchmark.h>
#include <omp.h>

#include "codt_point.h"
#include "energy/mesh_energy.hpp"
#include "test_meshes.hpp"

namespace {

constexpr int kCells = 12;  // 12³ cubes × 6 = 10 368 tetrahedra

void BM_EnergyGradient3D(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  const int threads = state.range(1) == 0 ? omp_get_max_threads() : static_cast<int>(state.range(1));
  const codt::mesh::BezierMesh mesh = codt::testing::make_curved_box_mesh(3, order, kCells, 0.2, 0.05, 7);
  codt::energy::MeshEnergy energy(mesh, codt::energy::make_element_basis(3, order));
  std::vector<double> gradient;
  for (auto _ : state) benchmark::DoNotOptimize(energy.energy_gradient(mesh.control_points, nullptr, threads, gradient));
  const double elements = static_cast<double>(energy.num_elements());
  const double points = elements * energy.basis().npoints;
  const double flops = points * codt_point_flops(3, energy.basis().nctrl);
  state.counters["threads"] = threads;
  state.counters["elements"] = elements;
  state.counters["cub_pts_per_elem"] = energy.basis().npoints;
  state.counters["flops_per_pt"] = codt_point_flops(3, energy.basis().nctrl);
  state.counters["elements/s"] = benchmark::Counter(elements, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["points/s"] = benchmark::Counter(points, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

// Orders 1–4, each with 1 thread and with every thread of the machine (0).
BENCHMARK(BM_EnergyGradient3D)
    ->ArgNames({"order", "threads"})
    ->ArgsProduct({{1, 2, 3, 4}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
