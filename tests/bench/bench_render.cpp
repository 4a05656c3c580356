// Embree ray tracer on a dam-break-like frame: seconds per 1280x720 frame at 4 samples per pixel,
// Mrays/s and water BVH build time, with 1 and 2 threads.
//
// The water mesh is a closed heightfield slab in the default dam-break tank (1.2 x 0.7 x 0.45 m):
// Ritter's (1892) dam-break depth h = (2 c0 - x'/t)^2 / (9 g) at t = 0.18 s for a 0.5 m column,
// c0 = sqrt(g H0), with a raised bore at the front and ripples, about 470k triangles.
// cpu_s/frame counts the CPU time of all threads. Set WCSPH_BENCH_PNG=/path/frame.png to write the
// last rendered frame.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "render/embree_renderer.h"
#include "render/geometry.h"
#include "render/image.h"

namespace {

using wcsph::render::EmbreeRenderer;

// CPU seconds used by the whole process (all threads): on a loaded machine this, not the wall
// time, shows what a frame costs.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
using Vec3 = Eigen::Vector3f;

wcsph::render::StaticGeometry dam_break_geometry() {
  wcsph::render::StaticGeometry g;
  g.tank = Eigen::AlignedBox3f(Vec3(0, 0, 0), Vec3(1.2f, 0.7f, 0.45f));
  g.obstacles.push_back(Eigen::AlignedBox3f(Vec3(0.85f, 0.0f, 0.18f), Vec3(0.93f, 0.12f, 0.27f)));
  return g;
}

// Water depth of the collapsing column at (x, z).
float depth(float x, float z) {
  const float g = 9.81f, h0 = 0.5f, x0 = 0.36f, t = 0.18f;
  const float c0 = std::sqrt(g * h0);
  const float xi = std::clamp((x - x0) / t, -c0, 2.0f * c0);
  float h = (2.0f * c0 - xi) * (2.0f * c0 - xi) / (9.0f * g);
  const float front = x0 + 2.0f * c0 * t;
  h += 0.05f * std::exp(-std::pow((x - (front - 0.06f)) / 0.05f, 2.0f));          // bore
  h += 0.006f * std::sin(31.0f * x + 7.0f * z) * std::cos(23.0f * z - 3.0f * x);  // ripples
  return std::max(h, 0.012f);
}

wcsph::Mesh dam_break_mesh(int nx, int nz) {
  const float x_lo = 0.003f, x_hi = 1.12f, z_lo = 0.003f, z_hi = 0.447f, y_bot = 0.002f;
  wcsph::Mesh m;
  auto grid = [&](int i, int j) {
    const float x = x_lo + (x_hi - x_lo) * static_cast<float>(i) / static_cast<float>(nx);
    const float z = z_lo + (z_hi - z_lo) * static_cast<float>(j) / static_cast<float>(nz);
    return Vec3(x, depth(x, z), z);
  };
  auto add_quad = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    m.triangles.push_back({a, b, c});
    m.triangles.push_back({a, c, d});
  };
  const auto idx = [&](int i, int j) { return static_cast<std::uint32_t>(i * (nz + 1) + j); };
  // Top: heightfield, normals from central differences.
  const float e = 1e-3f;
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= nz; ++j) {
      const Vec3 p = grid(i, j);
      m.vertices.push_back(p);
      const float dx = (depth(p.x() + e, p.z()) - depth(p.x() - e, p.z())) / (2 * e);
      const float dz = (depth(p.x(), p.z() + e) - depth(p.x(), p.z() - e)) / (2 * e);
      m.normals.push_back(Vec3(-dx, 1.0f, -dz).normalized());
    }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nz; ++j)
      add_quad(idx(i, j), idx(i, j + 1), idx(i + 1, j + 1), idx(i + 1, j));
  // Bottom.
  const auto bottom = static_cast<std::uint32_t>(m.vertices.size());
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= nz; ++j) {
      Vec3 p = grid(i, j);
      p.y() = y_bot;
      m.vertices.push_back(p);
      m.normals.push_back(Vec3(0, -1, 0));
    }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nz; ++j)
      add_quad(bottom + idx(i, j), bottom + idx(i + 1, j), bottom + idx(i + 1, j + 1),
               bottom + idx(i, j + 1));
  // Sides: own vertices (flat normals), same positions as the top and bottom edges.
  auto side = [&](int n, auto edge_point, const Vec3& normal) {
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    for (int k = 0; k <= n; ++k) {
      const Vec3 top = edge_point(k);
      m.vertices.push_back(top);
      m.vertices.push_back(Vec3(top.x(), y_bot, top.z()));
      m.normals.push_back(normal);
      m.normals.push_back(normal);
    }
    for (int k = 0; k < n; ++k) {
      const std::uint32_t t0 = base + 2 * k, b0 = t0 + 1, t1 = t0 + 2, b1 = t0 + 3;
      // Orient counter-clockwise seen from outside.
      const Vec3 gn = (m.vertices[b0] - m.vertices[t0]).cross(m.vertices[t1] - m.vertices[t0]);
      if (gn.dot(normal) > 0.0f)
        add_quad(t0, b0, b1, t1);
      else
        add_quad(t0, t1, b1, b0);
    }
  };
  side(
      nz, [&](int j) { return grid(0, j); }, Vec3(-1, 0, 0));
  side(
      nz, [&](int j) { return grid(nx, j); }, Vec3(1, 0, 0));
  side(
      nx, [&](int i) { return grid(i, 0); }, Vec3(0, 0, -1));
  side(
      nx, [&](int i) { return grid(i, nz); }, Vec3(0, 0, 1));
  return m;
}

void BM_RenderDamBreakFrame(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const auto geometry = dam_break_geometry();
  wcsph::render::Params params;
  params.width = 1280;
  params.height = 720;
  params.samples = 4;
  params.camera = wcsph::render::default_camera(geometry, 1280.0f / 720.0f);
  const auto mesh = dam_break_mesh(560, 210);
  EmbreeRenderer renderer(geometry, params);
  double build_ms = 0.0, trace_ms = 0.0, rays = 0.0;
  std::uint64_t frame = 0;
  wcsph::render::ImageF image;
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) {
    image = renderer.render(mesh, frame++);
    benchmark::DoNotOptimize(image.rgb.data());
    const auto& s = renderer.last_stats();
    build_ms += s.build_ms;
    trace_ms += s.trace_ms;
    rays += static_cast<double>(s.rays);
  }
  const double n = static_cast<double>(state.iterations());
  const double cpu = process_cpu_seconds() - cpu0;
  state.counters["cpu_s/frame"] = cpu / n;
  state.counters["Mrays/cpu_s"] = rays / cpu * 1e-6;
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["build_ms"] = build_ms / n;
  state.counters["trace_ms"] = trace_ms / n;
  state.counters["Mrays/s"] = rays / (trace_ms * 1e-3) * 1e-6;
  state.counters["rays/px"] = rays / n / (1280.0 * 720.0);
  if (const char* png = std::getenv("WCSPH_BENCH_PNG"))
    wcsph::render::write_png(std::string(png), wcsph::render::tone_map(image, params.exposure));
}
BENCHMARK(BM_RenderDamBreakFrame)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(2);

void BM_WaterBvhBuild(benchmark::State& state) {
  const auto geometry = dam_break_geometry();
  wcsph::render::Params params;
  params.width = 16;
  params.height = 9;
  params.samples = 1;
  params.camera = wcsph::render::default_camera(geometry, 16.0f / 9.0f);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<int>(state.range(0)));
  const auto mesh = dam_break_mesh(560, 210);
  EmbreeRenderer renderer(geometry, params);
  double build_ms = 0.0;
  for (auto _ : state) {
    renderer.render(mesh, 0);
    build_ms += renderer.last_stats().build_ms;
  }
  state.counters["build_ms"] = build_ms / static_cast<double>(state.iterations());
}
BENCHMARK(BM_WaterBvhBuild)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
