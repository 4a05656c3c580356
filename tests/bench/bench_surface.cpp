// Surface reconstruction throughput: particles/s and triangles/s on a
// dam-break-like frame (a slumped block running up the far wall, plus splash droplets),
// cell = 0.5 dx, 1 and 2 threads, isotropic and anisotropic kernels.
//   build-<you>/bin/bench_surface --benchmark_filter=...
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "surface/reconstruct.h"

namespace {

using wcsph::Mesh;
using wcsph::surface::Method;
using wcsph::surface::Params;
using wcsph::surface::ParticleInput;

constexpr float kDx = 0.01f;

// Water in a tank of L x (any) x W particles: surface height h(x) of a block that slumped
// towards x = L and runs up the wall there, plus 3 % of the particles as droplets and small
// clusters above the crest. Lattice positions jittered by 0.1 dx.
std::vector<Eigen::Vector3f> dam_break_frame(int L, std::mt19937& rng) {
  const int W = L / 4;
  const float H0 = 0.35f * L;
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  std::vector<Eigen::Vector3f> x;
  for (int i = 0; i < L; ++i) {
    const float s = (i + 0.5f) / L;
    const float h =
        H0 * (0.75f - 0.45f * s) + 0.5f * H0 * std::exp(-std::pow((1.0f - s) / 0.08f, 2));
    for (int k = 0; k < W; ++k)
      for (int j = 0; static_cast<float>(j) < h; ++j)
        x.push_back(Eigen::Vector3f(i + 0.5f + u(rng), j + 0.5f + u(rng), k + 0.5f + u(rng)) * kDx);
  }
  const std::size_t splash = x.size() * 3 / 100;
  std::uniform_real_distribution<float> ux(0.6f * L, 0.98f * L), uy(0.5f * H0, 1.6f * H0),
      uz(1.0f, W - 1.0f), off(-1.0f, 1.0f);
  std::uniform_int_distribution<int> size(1, 8);
  for (std::size_t n = 0; n < splash;) {
    const Eigen::Vector3f c(ux(rng), uy(rng), uz(rng));
    const int m = size(rng);
    for (int q = 0; q < m; ++q, ++n)
      x.push_back((c + Eigen::Vector3f(off(rng), off(rng), off(rng))) * kDx);
  }
  return x;
}

const std::vector<Eigen::Vector3f>& frame(std::size_t target) {
  static std::map<std::size_t, std::vector<Eigen::Vector3f>> cache;
  auto& x = cache[target];
  if (x.empty()) {
    int L = 40;
    for (int iter = 0; iter < 4; ++iter) {
      std::mt19937 rng(1);
      x = dam_break_frame(L, rng);
      L = static_cast<int>(std::round(L * std::cbrt(double(target) / x.size())));
    }
    std::mt19937 rng(1);
    x = dam_break_frame(L, rng);
  }
  return x;
}

Mesh run(const std::vector<Eigen::Vector3f>& x, Method method) {
  Params p;
  p.method = method;
  ParticleInput in;
  in.positions = x;
  in.mass = 1000.0f * kDx * kDx * kDx;
  in.rest_density = 1000.0f;
  in.spacing = kDx;
  return wcsph::surface::reconstruct(in, p);
}

// args: particles, threads, method (0 isotropic, 1 anisotropic)
void BM_Reconstruct(benchmark::State& state) {
  const auto& x = frame(static_cast<std::size_t>(state.range(0)));
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(1));
  const Method method = state.range(2) ? Method::kAnisotropic : Method::kIsotropic;
  std::size_t tris = 0;
  for (auto _ : state) {
    const Mesh m = run(x, method);
    tris = m.triangles.size();
    benchmark::DoNotOptimize(m.vertices.data());
  }
  state.counters["particles"] = static_cast<double>(x.size());
  state.counters["triangles"] = static_cast<double>(tris);
  state.counters["particles/s"] = benchmark::Counter(
      static_cast<double>(x.size()) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["triangles/s"] = benchmark::Counter(static_cast<double>(tris) * state.iterations(),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Reconstruct)
    ->ArgNames({"n", "threads", "aniso"})
    ->ArgsProduct({{100000, 1000000}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Anisotropic / isotropic wall time on the same frame, alternating within one iteration.
void BM_AnisoOverIso(benchmark::State& state) {
  const auto& x = frame(static_cast<std::size_t>(state.range(0)));
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, state.range(1));
  double iso = 0.0, aniso = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(run(x, Method::kIsotropic).triangles.size());
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(run(x, Method::kAnisotropic).triangles.size());
    const auto t2 = std::chrono::steady_clock::now();
    iso += std::chrono::duration<double>(t1 - t0).count();
    aniso += std::chrono::duration<double>(t2 - t1).count();
  }
  state.counters["aniso/iso"] = aniso / iso;
  state.counters["iso_s"] = iso / state.iterations();
  state.counters["aniso_s"] = aniso / state.iterations();
}
BENCHMARK(BM_AnisoOverIso)
    ->ArgNames({"n", "threads"})
    ->ArgsProduct({{100000, 1000000}, {2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
