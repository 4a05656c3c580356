// Image comparison for visual-regression snapshots (`wcsph compare`).
//
// Per-pixel error e = max over the R, G, B channels of |a - b| / 255, in [0, 1] (the
// "max channel" metric of reftest-style snapshot tools). A comparison passes when at most
// `fail_percent` % of the pixels have e > threshold and no pixel has e > hard_fail (like reftest's
// fuzzy(max difference, pixel count) annotation). PSNR = 10 log10(255^2 / MSE), MSE over all
// channel values; +inf for identical images.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "render/image.h"

namespace wcsph::render {

struct CompareOptions {
  double threshold = 0.016;   // per-pixel error above which a pixel counts as failing, in [0, 1]
  double fail_percent = 1.0;  // largest share of failing pixels that still passes, in [0, 100]
  double hard_fail = 0.3;     // any pixel above this fails the comparison outright, in [0, 1]
};

struct CompareResult {
  bool pass = false;
  double mean_error = 0.0;         // mean of the per-pixel error over all pixels
  double max_error = 0.0;          // largest per-pixel error
  double psnr_db = 0.0;            // +inf when identical
  double failing_percent = 0.0;    // 100 * failing_pixels / pixels
  std::size_t failing_pixels = 0;  // pixels with error > threshold
  std::size_t pixels = 0;
  // Amplified difference, the size of the inputs: unchanged pixels show the reference's luminance
  // dimmed to a quarter; 0 < e <= threshold in blue (brightness grows with e / threshold);
  // threshold < e <= hard_fail from red (just above threshold) to yellow (at hard_fail);
  // e > hard_fail in magenta.
  Image8 diff;
};

// Compares two images of the same size. Throws std::invalid_argument on different sizes or an
// inconsistent pixel buffer.
CompareResult compare_images(const Image8& reference, const Image8& candidate,
                             const CompareOptions& options);

// Alternate baselines: for "dir/ref.png" returns the existing files among dir/ref.png,
// dir/ref_1.png, dir/ref_2.png, ... (any dir/ref_<N>.png, N a decimal number), the base file first,
// then by increasing N. Empty when none exists.
std::vector<std::string> baseline_variants(const std::string& reference_path);

}  // namespace wcsph::render
