// Images: a linear-light float framebuffer and the 8-bit sRGB image written as PNG.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wcsph::render {

// Linear RGB radiance, row 0 at the top.
struct ImageF {
  int width = 0, height = 0;
  std::vector<float> rgb;  // 3 floats per pixel

  ImageF() = default;
  ImageF(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, 0.0f) {}
  float* at(int x, int y) { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
  const float* at(int x, int y) const { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
};

// 8-bit sRGB-encoded RGB, row 0 at the top.
struct Image8 {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel

  Image8() = default;
  Image8(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, 0) {}
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
  const std::uint8_t* at(int x, int y) const {
    return &rgb[(static_cast<size_t>(y) * width + x) * 3];
  }
  bool operator==(const Image8&) const = default;
};

// Linear -> sRGB transfer function (IEC 61966-2-1), input clamped to [0, 1].
float linear_to_srgb(float linear);
float srgb_to_linear(float encoded);

// Exposure (multiplier), ACES filmic tone curve (Narkowicz 2015 fit), sRGB encode, 8-bit round.
Image8 tone_map(const ImageF& image, float exposure = 1.0f);

// Writes an 8-bit RGB PNG with an sRGB chunk, atomically (io::write_atomic), so a failed or
// interrupted write never leaves a truncated file. Throws std::runtime_error naming the path.
void write_png(const std::string& path, const Image8& image);

// Reads any legal PNG (palette, grey, RGB, with or without alpha, 1 to 16 bits, interlaced or
// not) into 8-bit RGB; alpha is dropped. Throws std::runtime_error naming the path on a missing,
// truncated, corrupt or non-PNG file, and on one whose header claims more pixels than the file
// can hold or than 2^28.
Image8 read_png(const std::string& path);

}  // namespace wcsph::render
