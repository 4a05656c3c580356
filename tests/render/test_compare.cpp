// render::compare_images and render::baseline_variants.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/compare.h"
#include "render/image.h"

namespace wcsph::render {
namespace {

constexpr int W = 160, H = 90;

// Deterministic value noise: every channel of every pixel an independent byte.
Image8 noise(int w = W, int h = H, std::uint32_t seed = 12345u) {
  Image8 image(w, h);
  std::uint32_t s = seed;
  for (auto& v : image.rgb) {
    s = s * 1664525u + 1013904223u;
    v = static_cast<std::uint8_t>(s >> 24);
  }
  return image;
}

// 8x8-pixel checkerboard of two mid-grey-ish colours.
Image8 checker(int w = W, int h = H) {
  Image8 image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool dark = ((x / 8) + (y / 8)) % 2 == 0;
      std::uint8_t* p = image.at(x, y);
      p[0] = dark ? 40 : 200, p[1] = dark ? 60 : 180, p[2] = dark ? 90 : 150;
    }
  return image;
}

// Shifts right by one pixel, repeating the first column.
Image8 shift_right(const Image8& in) {
  Image8 out(in.width, in.height);
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y)[c] = in.at(x > 0 ? x - 1 : 0, y)[c];
  return out;
}

bool is_gray(const std::uint8_t* p) {
  return p[0] == p[1] && p[1] == p[2];
}

TEST(Compare, IdenticalImagesPassWithInfinitePsnr) {
  const Image8 a = noise();
  const CompareResult r = compare_images(a, a, {});
  EXPECT_TRUE(r.pass);
  EXPECT_EQ(r.mean_error, 0.0);
  EXPECT_EQ(r.max_error, 0.0);
  EXPECT_TRUE(std::isinf(r.psnr_db) && r.psnr_db > 0);
  EXPECT_EQ(r.failing_pixels, 0u);
  EXPECT_EQ(r.failing_percent, 0.0);
  EXPECT_EQ(r.pixels, static_cast<std::size_t>(W * H));
  ASSERT_EQ(r.diff.width, W);
  ASSERT_EQ(r.diff.height, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) ASSERT_TRUE(is_gray(r.diff.at(x, y))) << x << "," << y;
}

TEST(Compare, OnePixelChangeBelowThresholdPassesWithExactStatistics) {
  const Image8 a = checker();
  Image8 b = a;
  b.at(17, 33)[1] += 4;  // 4/255 = 0.01569 < 0.016
  const CompareResult r = compare_images(a, b, {});
  EXPECT_TRUE(r.pass);
  EXPECT_EQ(r.failing_pixels, 0u);
  EXPECT_DOUBLE_EQ(r.max_error, 4.0 / 255.0);
  EXPECT_DOUBLE_EQ(r.mean_error, 4.0 / 255.0 / (W * H));
  // MSE over all 3 W H channel values = 16 / (3 W H)
  EXPECT_NEAR(r.psnr_db, 10.0 * std::log10(255.0 * 255.0 * 3.0 * W * H / 16.0), 1e-9);
  // sub-threshold change shown in blue, the rest grey
  const std::uint8_t* d = r.diff.at(17, 33);
  EXPECT_EQ(d[0], 0);
  EXPECT_EQ(d[1], 0);
  EXPECT_GT(d[2], 128);
  EXPECT_TRUE(is_gray(r.diff.at(16, 33)));
}

TEST(Compare, OnePixelAboveThresholdCountsButStillPassesUnderFailPercent) {
  const Image8 a = checker();
  Image8 b = a;
  b.at(5, 5)[0] += 5;  // 5/255 = 0.0196 > 0.016
  const CompareResult r = compare_images(a, b, {});
  EXPECT_EQ(r.failing_pixels, 1u);
  EXPECT_DOUBLE_EQ(r.failing_percent, 100.0 / (W * H));
  EXPECT_TRUE(r.pass);  // 1 of 14400 pixels is far below 1 %
  // with no tolerance for failing pixels it fails
  EXPECT_FALSE(compare_images(a, b, {.threshold = 0.016, .fail_percent = 0.0}).pass);
  // failing pixel drawn red (no green: just above the threshold)
  EXPECT_EQ(r.diff.at(5, 5)[0], 255);
  EXPECT_LT(r.diff.at(5, 5)[1], 10);
  EXPECT_EQ(r.diff.at(5, 5)[2], 0);
}

TEST(Compare, ShiftedByOnePixelFails) {
  for (const Image8& a : {noise(), checker()}) {
    const CompareResult r = compare_images(a, shift_right(a), {});
    EXPECT_FALSE(r.pass);
    EXPECT_GT(r.failing_percent, 10.0);  // checker: every 8th column flips; noise: nearly all
    EXPECT_GT(r.max_error, 0.3);
  }
}

TEST(Compare, HardFailTriggersOnASingleVeryDifferentPixel) {
  const Image8 a = checker();
  Image8 b = a;
  b.at(80, 45)[2] = 255;  // was 90 or 150: error >= 105/255 = 0.41
  const CompareResult r = compare_images(a, b, {});
  EXPECT_EQ(r.failing_pixels, 1u);
  EXPECT_LT(r.failing_percent, 1.0);
  EXPECT_FALSE(r.pass);
  const std::uint8_t* d = r.diff.at(80, 45);
  EXPECT_TRUE(d[0] == 255 && d[1] == 0 && d[2] == 255);  // magenta
  // at the limit itself it does not exceed hard_fail
  CompareOptions at_limit;
  at_limit.hard_fail = r.max_error;
  EXPECT_TRUE(compare_images(a, b, at_limit).pass);
  at_limit.hard_fail = std::nextafter(r.max_error, 0.0);
  EXPECT_FALSE(compare_images(a, b, at_limit).pass);
}

TEST(Compare, FailPercentBoundaryIsInclusive) {
  const Image8 a(100, 100);  // black
  Image8 b = a;
  for (int i = 0; i < 100; ++i) b.rgb[3 * i] = 20;  // exactly 1 % of the pixels, error 0.078
  EXPECT_TRUE(compare_images(a, b, {}).pass);
  b.rgb[3 * 100] = 20;  // 1.01 %
  const CompareResult r = compare_images(a, b, {});
  EXPECT_EQ(r.failing_pixels, 101u);
  EXPECT_FALSE(r.pass);
}

TEST(Compare, ZeroThresholdFailsAnyDifference) {
  const Image8 a = noise(10, 10);
  Image8 b = a;
  b.rgb[0] ^= 1;
  const CompareOptions strict{.threshold = 0.0, .fail_percent = 0.0, .hard_fail = 1.0};
  EXPECT_TRUE(compare_images(a, a, strict).pass);
  EXPECT_FALSE(compare_images(a, b, strict).pass);
}

TEST(Compare, UniformOffsetHasAnalyticPsnr) {
  const Image8 a = checker();
  Image8 b = a;
  for (auto& v : b.rgb) v += 3;
  const CompareResult r = compare_images(a, b, {});
  EXPECT_NEAR(r.psnr_db, 20.0 * std::log10(255.0 / 3.0), 1e-9);
  EXPECT_DOUBLE_EQ(r.mean_error, 3.0 / 255.0);
  EXPECT_TRUE(r.pass);
}

TEST(Compare, DifferentSizesThrow) {
  EXPECT_THROW(compare_images(noise(160, 90), noise(90, 160), {}), std::invalid_argument);
  EXPECT_THROW(compare_images(noise(160, 90), noise(160, 91), {}), std::invalid_argument);
  Image8 broken = noise(4, 4);
  broken.rgb.pop_back();
  EXPECT_THROW(compare_images(broken, noise(4, 4), {}), std::invalid_argument);
}

class BaselineVariants : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(WCSPH_TEST_WORK_DIR) / "compare_variants" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  std::string touch(const std::string& name) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << "x";
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(BaselineVariants, BaseFirstThenByNumber) {
  const std::string ref = touch("ref.png");
  const std::string r1 = touch("ref_1.png"), r2 = touch("ref_2.png"), r10 = touch("ref_10.png");
  for (const char* decoy : {"ref_x.png", "ref_.png", "ref_1.jpg", "other_1.png", "ref_1a.png",
                            "ref1.png", "xref_3.png"})
    touch(decoy);
  std::filesystem::create_directories(dir_ / "ref_3.png");  // a folder, not a file
  EXPECT_EQ(baseline_variants(ref), (std::vector<std::string>{ref, r1, r2, r10}));
}

TEST_F(BaselineVariants, AlternatesWithoutBase) {
  const std::string r2 = touch("ref_2.png");
  EXPECT_EQ(baseline_variants((dir_ / "ref.png").string()), (std::vector<std::string>{r2}));
}

TEST_F(BaselineVariants, NoneExist) {
  EXPECT_TRUE(baseline_variants((dir_ / "ref.png").string()).empty());
  EXPECT_TRUE(baseline_variants((dir_ / "no_such_dir" / "ref.png").string()).empty());
}

}  // namespace
}  // namespace wcsph::render
