// Shape preparation for a 1M-triangle mesh: a unit sphere by icosphere subdivision
// (level 8: 1,310,720 triangles), 1 and 2 threads: the tree (MeshBvh), surface sampling with the
// box layer's offset (sample_surface) plus Akinci volumes, and filling on the lattice
// (fill_inside) at dx = 0.01 (126k samples, 4.2M particles inside). Target: under 10 s for all
// of it on 2 cores.
//   build-<you>/bin/bench_shapes --benchmark_filter=...
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "sim/kernels.h"
#include "sim/shapes.h"
#include "tests/sim/test_meshes.h"

namespace {

using namespace wcsph::sim;

constexpr double kDx = 0.01;

const TriangleMesh& sphere() {
  static const TriangleMesh m = test::icosphere(8);
  return m;
}

void BM_Tree(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, state.range(0));
  sphere();  // generated outside the timing
  for (auto _ : state) {
    MeshBvh bvh(sphere());
    benchmark::DoNotOptimize(bvh.triangle_count());
  }
  state.counters["triangles"] = static_cast<double>(sphere().size());
}

void BM_Sample(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, state.range(0));
  const MeshBvh bvh(sphere());
  const CubicSplineKernel<3> kernel(1.2 * kDx);
  std::size_t n = 0;
  for (auto _ : state) {
    const SurfaceSamples<3> s = sample_surface(sphere(), bvh, kDx, 1.1 * kDx);
    const std::vector<double> psi = akinci_volumes<3>(s, kernel, 1000.0, 4.0);
    n = s.size();
    benchmark::DoNotOptimize(psi.data());
  }
  state.counters["samples"] = static_cast<double>(n);
}

void BM_Fill(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, state.range(0));
  const MeshBvh bvh(sphere());
  std::size_t n = 0, tested = 0;
  for (auto _ : state) {
    const FillResult<3> f = fill_inside(bvh, Eigen::Vector3d::Zero(), kDx);
    n = f.points.size();
    tested = f.tested;
  }
  state.counters["inside"] = static_cast<double>(n);
  state.counters["tested"] = static_cast<double>(tested);
}

// The whole preparation of one mesh obstacle and one mesh fluid volume: tree, samples, volumes,
// fill (the "sampling and inside-test speed").
void BM_All(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, state.range(0));
  const CubicSplineKernel<3> kernel(1.2 * kDx);
  sphere();  // generated outside the timing
  for (auto _ : state) {
    const MeshBvh bvh(sphere());
    const SurfaceSamples<3> s = sample_surface(sphere(), bvh, kDx, 1.1 * kDx);
    const std::vector<double> psi = akinci_volumes<3>(s, kernel, 1000.0, 4.0);
    const FillResult<3> f = fill_inside(bvh, Eigen::Vector3d::Zero(), kDx);
    benchmark::DoNotOptimize(psi.data());
    benchmark::DoNotOptimize(f.points.data());
  }
}

BENCHMARK(BM_Tree)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_Sample)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_Fill)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_All)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
