// Embree ray tracer: a water ball over a checker floor (inverted refracted image), Beer-Lambert
// absorption through slabs, bitwise determinism across thread counts, depth cap, mesh validation.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "render/embree_renderer.h"
#include "render/image.h"

namespace wcsph::render {
namespace {

using Vec3 = Eigen::Vector3f;

// Icosphere of the given radius: `levels` midpoint subdivisions of an icosahedron, triangles
// counter-clockwise seen from outside, normals radial.
Mesh icosphere(const Vec3& centre, float radius, int levels) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const auto id = static_cast<std::uint32_t>(v.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    for (const auto& tri : f) {
      const std::uint32_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                          c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  Mesh m;
  for (const auto& p : v) {
    m.vertices.push_back(centre + radius * p);
    m.normals.push_back(p);
  }
  for (auto tri : f) {
    const Vec3 n = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]);
    if (n.dot(v[tri[0]] + v[tri[1]] + v[tri[2]]) < 0.0f) std::swap(tri[1], tri[2]);
    m.triangles.push_back(tri);
  }
  return m;
}

// Axis-aligned box with per-face vertices and outward face normals.
Mesh box_mesh(const Vec3& lo, const Vec3& hi) {
  Mesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      Vec3 n = Vec3::Zero();
      n[axis] = side ? 1.0f : -1.0f;
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (auto [cu, cw] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{1, 1}, std::pair{0, 1}}) {
        Vec3 p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[u] = cu ? hi[u] : lo[u];
        p[w] = cw ? hi[w] : lo[w];
        m.vertices.push_back(p);
        m.normals.push_back(n);
      }
      std::array<std::uint32_t, 3> t0{base, base + 1, base + 2}, t1{base, base + 2, base + 3};
      const Vec3 gn =
          (m.vertices[base + 1] - m.vertices[base]).cross(m.vertices[base + 2] - m.vertices[base]);
      if (gn.dot(n) < 0.0f) {
        std::swap(t0[1], t0[2]);
        std::swap(t1[1], t1[2]);
      }
      m.triangles.push_back(t0);
      m.triangles.push_back(t1);
    }
  return m;
}

// Flat checker floor seen from straight above: tank [-1, 1] x [0, 0.05] x [-1, 1].
struct TopDown {
  StaticGeometry geometry;
  Params params;
  float cell;
  TopDown(int w, int h, int samples) {
    geometry.tank = Eigen::AlignedBox3f(Vec3(-1, 0, -1), Vec3(1, 0.05f, 1));
    cell = checker_cell_size(geometry);
    params.width = w;
    params.height = h;
    params.samples = samples;
    // Over the middle of the edge between cells (0, -1) (dark) and (0, 0) (light).
    params.camera.position = Vec3(0.5f * cell, 2.5f, 0.0f);
    params.camera.look_at = Vec3(0.5f * cell, 0.0f, 0.0f);
    params.camera.up = Vec3(0, 0, -1);  // image right = +x, image down = +z
    params.camera.fov_deg = 40.0f;
    params.sun_direction = Vec3(1.0f, 0.7f, 0.0f);  // shadow falls well to the side
  }
};

float luminance(const ImageF& img, int x, int y) {
  const float* p = img.at(x, y);
  return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
}

// Mean luminance of the two centre columns in a row.
float row_lum(const ImageF& img, int y) {
  return 0.5f * (luminance(img, img.width / 2 - 1, y) + luminance(img, img.width / 2, y));
}

TEST(EmbreeRenderer, WaterBallShowsTheCheckerInverted) {
  TopDown scene(128, 96, 1);
  ASSERT_NEAR(scene.cell, 2.0f / 12.0f, 1e-6f);
  EmbreeRenderer renderer(scene.geometry, scene.params);
  const ImageF direct = renderer.render(Mesh{}, 0);
  // Ball radius R, centre 4R above the floor: beyond the focal length (2R from the centre for
  // n = 4/3), so the ball lens forms an inverted image of the floor.
  const float r = 0.2f;
  const ImageF ball = renderer.render(icosphere(Vec3(0.5f * scene.cell, 4 * r, 0), r, 4), 0);
  const int cy = scene.params.height / 2;
  for (int j = 0; j < 3; ++j) {
    const int below = cy + j, above = cy - 1 - j;  // +z (light cell) and -z (dark cell)
    EXPECT_GT(row_lum(direct, below), 2.0f * row_lum(direct, above)) << "floor, offset " << j;
    EXPECT_LT(2.0f * row_lum(ball, below), row_lum(ball, above)) << "through ball, offset " << j;
  }
  std::filesystem::create_directories(WCSPH_TEST_WORK_DIR);
  write_png(std::string(WCSPH_TEST_WORK_DIR) + "/water_ball.png", tone_map(ball));
  // Far from the ball the floor is unchanged.
  EXPECT_EQ(luminance(direct, 2, 2), luminance(ball, 2, 2));
}

TEST(EmbreeRenderer, ClockwiseWindingWithOutwardNormalsIsUnderstood) {
  // Same inverted image when the mesh is wound the other way but its normals point outwards.
  TopDown scene(128, 96, 1);
  EmbreeRenderer renderer(scene.geometry, scene.params);
  Mesh ball = icosphere(Vec3(0.5f * scene.cell, 0.8f, 0), 0.2f, 4);
  for (auto& t : ball.triangles) std::swap(t[1], t[2]);
  const ImageF img = renderer.render(ball, 0);
  const int cy = scene.params.height / 2;
  for (int j = 0; j < 3; ++j)
    EXPECT_LT(2.0f * row_lum(img, cy + j), row_lum(img, cy - 1 - j)) << "offset " << j;
}

TEST(EmbreeRenderer, WaterRestingOnTheFloorHasNoSurfaceAcne) {
  // A slab whose bottom face lies exactly on the floor must look like one whose bottom is sunk
  // below the floor (the floor bounds the water either way).
  TopDown scene(64, 48, 1);
  scene.params.sun_direction = Vec3(0.3f, 1.0f, 0.2f);
  EmbreeRenderer renderer(scene.geometry, scene.params);
  const Vec3 c(0.5f * scene.cell, 0.0f, 0.5f * scene.cell);
  const ImageF on =
      renderer.render(box_mesh(c + Vec3(-0.5f, 0, -0.5f), c + Vec3(0.5f, 0.2f, 0.5f)), 0);
  const ImageF sunk =
      renderer.render(box_mesh(c + Vec3(-0.5f, -0.05f, -0.5f), c + Vec3(0.5f, 0.2f, 0.5f)), 0);
  double worst = 0.0;
  for (int y = 8; y < 40; ++y)
    for (int x = 12; x < 52; ++x)
      worst = std::max(worst, std::abs(double(luminance(on, x, y)) - luminance(sunk, x, y)) /
                                  (1e-3 + luminance(sunk, x, y)));
  EXPECT_LT(worst, 0.02);
}

TEST(EmbreeRenderer, LowWaterBallShowsTheCheckerUpright) {
  // Control for the test above: floor inside the focal length -> upright, magnified image.
  TopDown scene(128, 96, 1);
  EmbreeRenderer renderer(scene.geometry, scene.params);
  const float r = 0.2f;
  const ImageF ball = renderer.render(icosphere(Vec3(0.5f * scene.cell, 1.3f * r, 0), r, 4), 0);
  const int cy = scene.params.height / 2;
  for (int j = 0; j < 3; ++j)
    EXPECT_GT(row_lum(ball, cy + j), 2.0f * row_lum(ball, cy - 1 - j)) << "offset " << j;
}

TEST(EmbreeRenderer, ByteIdenticalWithOneAndTwoThreads) {
  TopDown scene(96, 64, 4);
  const float r = 0.2f;
  const Mesh ball = icosphere(Vec3(0.5f * scene.cell, 4 * r, 0), r, 4);
  auto render_with = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    EmbreeRenderer renderer(scene.geometry, scene.params);
    return renderer.render(ball, 7);
  };
  const ImageF one = render_with(1), two = render_with(2);
  ASSERT_EQ(one.rgb.size(), two.rgb.size());
  EXPECT_EQ(std::memcmp(one.rgb.data(), two.rgb.data(), one.rgb.size() * sizeof(float)), 0);
  EXPECT_EQ(tone_map(one), tone_map(two));
  for (float v : one.rgb) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f);
}

TEST(EmbreeRenderer, AntiAliasingSamplesDependOnTheFrameIndex) {
  TopDown scene(64, 48, 2);
  EmbreeRenderer renderer(scene.geometry, scene.params);
  const ImageF a = renderer.render(Mesh{}, 1);
  const ImageF b = renderer.render(Mesh{}, 1);
  const ImageF c = renderer.render(Mesh{}, 2);
  EXPECT_EQ(a.rgb, b.rgb);  // same frame, same samples
  EXPECT_NE(a.rgb, c.rgb);  // jitter differs on the checker edges
}

TEST(EmbreeRenderer, BeerLambertAbsorptionPerChannel) {
  // Slabs of thickness d, 2d, 3d with the same top face, seen straight down over a light cell, lit
  // by the sky only. Every term that reaches the floor and back crosses the slab twice, so
  // L(k d) = A + B x^k with x = exp(-2 sigma d); A (top-face reflection) cancels in differences:
  // x = (L2 - L3) / (L1 - L2), per channel.
  Params params;
  params.width = 32;
  params.height = 32;
  params.samples = 1;
  StaticGeometry geometry;
  geometry.tank = Eigen::AlignedBox3f(Vec3(-1, 0, -1), Vec3(1, 0.05f, 1));
  const float c = checker_cell_size(geometry);
  const Vec3 spot(0.5f * c, 0.0f, 0.5f * c);  // centre of light cell (0, 0)
  params.camera.position = spot + Vec3(0, 2.0f, 0);
  params.camera.look_at = spot;
  params.camera.up = Vec3(0, 0, -1);
  params.sun_direction = Vec3(0, -1, 0);  // sun below the horizon: sky light only
  params.water.absorption = Vec3(4.0f, 1.2f, 0.6f);
  EmbreeRenderer renderer(geometry, params);
  const float d = 0.1f, top = 0.5f;
  float L[3][3];
  for (int k = 1; k <= 3; ++k) {
    const ImageF img = renderer.render(
        box_mesh(spot + Vec3(-0.3f, top - k * d, -0.3f), spot + Vec3(0.3f, top, 0.3f)), 0);
    for (int ch = 0; ch < 3; ++ch) L[k - 1][ch] = img.at(16, 16)[ch];
  }
  for (int ch = 0; ch < 3; ++ch) {
    const float x = (L[1][ch] - L[2][ch]) / (L[0][ch] - L[1][ch]);
    const float expected = std::exp(-2.0f * params.water.absorption[ch] * d);
    EXPECT_NEAR(x, expected, 0.01f * expected) << "channel " << ch;
  }
  EXPECT_LT(L[0][0] / L[0][2], 0.8f);  // red absorbed most: water looks blue-green
}

TEST(EmbreeRenderer, NearWallsDoNotHideTheWater) {
  StaticGeometry geometry;
  geometry.tank = Eigen::AlignedBox3f(Vec3(0, 0, 0), Vec3(1.6f, 0.6f, 0.6f));
  Params params;
  params.width = 96;
  params.height = 54;
  params.samples = 1;
  params.camera = default_camera(geometry, 96.0f / 54.0f);
  EmbreeRenderer renderer(geometry, params);
  const Vec3 centre(0.8f, 0.2f, 0.3f);
  const ImageF empty = renderer.render(Mesh{}, 0);
  const ImageF ball = renderer.render(icosphere(centre, 0.15f, 3), 0);
  const Camera cam(params.camera, params.width, params.height);
  float px, py, depth;
  ASSERT_TRUE(cam.project(centre, px, py, depth));
  const int x = static_cast<int>(px), y = static_cast<int>(py);
  float diff = 0.0f;
  for (int ch = 0; ch < 3; ++ch) diff += std::abs(ball.at(x, y)[ch] - empty.at(x, y)[ch]);
  EXPECT_GT(diff, 0.05f);
  // The back wall (inside facing the camera) is drawn: above the water line, inside the tank.
  ASSERT_TRUE(cam.project(Vec3(0.8f, 0.5f, 0.0f), px, py, depth));
  const float* wall = empty.at(static_cast<int>(px), static_cast<int>(py));
  EXPECT_GT(wall[0] + wall[1] + wall[2], 0.1f);
}

TEST(EmbreeRenderer, WallsAreLitByTheSky) {
  // Sky light only: the side walls and the back wall (all vertical, same albedo between the grid
  // lines) receive the same sky term; the opposite wall must not shadow it.
  StaticGeometry geometry;
  geometry.tank = Eigen::AlignedBox3f(Vec3(0, 0, 0), Vec3(1.2f, 0.7f, 0.45f));
  Params params;
  params.width = 96;
  params.height = 64;
  params.samples = 1;
  params.camera.position = Vec3(0.6f, 1.5f, 2.5f);
  params.camera.look_at = Vec3(0.6f, 0.2f, 0.2f);
  params.sun_direction = Vec3(0, -1, 0);
  EmbreeRenderer renderer(geometry, params);
  const ImageF img = renderer.render(Mesh{}, 0);
  const Camera cam(params.camera, params.width, params.height);
  auto lum_at = [&](const Vec3& p) {
    float px, py, depth;
    EXPECT_TRUE(cam.project(p, px, py, depth));
    return luminance(img, static_cast<int>(px), static_cast<int>(py));
  };
  // (The side walls are seen at a grazing angle, so their grid lines are filtered into the pixel
  // more than on the back wall: equal to within the line coverage, not exactly.)
  const float back = lum_at(Vec3(0.65f, 0.45f, 0.0f));
  EXPECT_GT(back, 0.1f);
  for (const Vec3& side : {Vec3(0.0f, 0.45f, 0.25f), Vec3(1.2f, 0.45f, 0.25f)}) {
    EXPECT_GT(lum_at(side), 0.85f * back);
    EXPECT_LT(lum_at(side), 1.05f * back);
  }
}

TEST(EmbreeRenderer, WallsCastSunShadowsOnTheFloor) {
  // Sun at 45 degrees from +x: the 0.5 m wall at x = 1 shades the floor over x in [0.5, 1].
  StaticGeometry geometry;
  geometry.tank = Eigen::AlignedBox3f(Vec3(-1, 0, -1), Vec3(1, 0.5f, 1));
  const float c = checker_cell_size(geometry);
  Params params;
  params.width = 96;
  params.height = 96;
  params.samples = 1;
  params.camera.position = Vec3(0, 3, 0);
  params.camera.look_at = Vec3(0, 0, 0);
  params.camera.up = Vec3(0, 0, -1);
  params.camera.fov_deg = 50.0f;
  params.sun_direction = Vec3(1, 1, 0);
  EmbreeRenderer renderer(geometry, params);
  const ImageF img = renderer.render(Mesh{}, 0);
  const Camera cam(params.camera, params.width, params.height);
  auto lum_at = [&](const Vec3& p) {
    float px, py, depth;
    EXPECT_TRUE(cam.project(p, px, py, depth));
    return luminance(img, static_cast<int>(px), static_cast<int>(py));
  };
  // Centres of two light cells, (0, 0) in the sun and (4, 0) in the wall's shadow.
  const float lit = lum_at(Vec3(0.5f * c, 0, 0.5f * c));
  const float shaded = lum_at(Vec3(4.5f * c, 0, 0.5f * c));
  EXPECT_LT(shaded, 0.6f * lit);
  EXPECT_GT(shaded, 0.2f * lit);  // the sky still lights it
}

TEST(EmbreeRenderer, DistantGroundGridDoesNotFlicker) {
  // Looking towards the horizon over the ground grid: the lines become thinner than a pixel. The
  // box-filtered texture keeps consecutive frames (different sub-pixel jitter) nearly equal.
  StaticGeometry geometry;
  geometry.tank = Eigen::AlignedBox3f(Vec3(-0.5f, 0, -0.5f), Vec3(0.5f, 0.3f, 0.5f));
  Params params;
  params.width = 96;
  params.height = 64;
  params.samples = 2;
  params.camera.position = Vec3(0.1f, 2.0f, 6.0f);
  params.sun_direction = Vec3(0, -1, 0);  // sky light only: isolate the texture
  params.camera.look_at = Vec3(0.1f, 0.0f, -10.0f);
  EmbreeRenderer renderer(geometry, params);
  const ImageF a = renderer.render(Mesh{}, 1), b = renderer.render(Mesh{}, 2);
  const Camera cam(params.camera, params.width, params.height);
  float px, depth, py_far, py_near;
  ASSERT_TRUE(cam.project(Vec3(0.1f, 0.0f, -10.0f), px, py_far, depth));  // below the horizon
  ASSERT_TRUE(cam.project(Vec3(0.1f, 0.0f, -2.0f), px, py_near, depth));  // beyond the tank
  ASSERT_GT(py_near - py_far, 4.0f);
  double diff = 0.0, sum = 0.0;
  for (int y = static_cast<int>(py_far) + 1; y < static_cast<int>(py_near); ++y)
    for (int x = 0; x < params.width; ++x) {
      diff += std::abs(luminance(a, x, y) - luminance(b, x, y));
      sum += luminance(a, x, y);
    }
  EXPECT_LT(diff / sum, 0.005);
}

TEST(EmbreeRenderer, DepthCapStopsPaths) {
  TopDown scene(64, 48, 1);
  scene.params.max_depth = 1;  // the camera ray may not continue past the water surface
  EmbreeRenderer renderer(scene.geometry, scene.params);
  const ImageF img = renderer.render(icosphere(Vec3(0.5f * scene.cell, 0.8f, 0.0f), 0.2f, 3), 0);
  const float* centre = img.at(32, 24);
  EXPECT_EQ(centre[0] + centre[1] + centre[2], 0.0f);
  EXPECT_GT(luminance(img, 1, 1), 0.0f);
}

TEST(EmbreeRenderer, RejectsBadMeshesAndParameters) {
  TopDown scene(32, 24, 1);
  EmbreeRenderer renderer(scene.geometry, scene.params);
  Mesh bad = icosphere(Vec3(0, 0.5f, 0), 0.2f, 1);
  bad.triangles[3][1] = static_cast<std::uint32_t>(bad.vertices.size());
  EXPECT_THROW(renderer.render(bad, 0), RenderError);
  // The renderer still works after the error; normals are optional.
  Mesh flat = icosphere(Vec3(0, 0.5f, 0), 0.2f, 1);
  flat.normals.clear();
  const ImageF img = renderer.render(flat, 0);
  for (float v : img.rgb) ASSERT_TRUE(std::isfinite(v));
  Params p = scene.params;
  p.samples = 0;
  EXPECT_THROW(EmbreeRenderer(scene.geometry, p), std::invalid_argument);
  p = scene.params;
  p.width = -3;
  EXPECT_THROW(EmbreeRenderer(scene.geometry, p), std::invalid_argument);
  StaticGeometry no_tank;
  EXPECT_THROW(EmbreeRenderer(no_tank, scene.params), std::invalid_argument);
}

}  // namespace
}  // namespace wcsph::render
