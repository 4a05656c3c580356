#include "render/image.h"

#include <png.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.h"

namespace wcsph::render {

float linear_to_srgb(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

namespace {
// ACES filmic approximation (Narkowicz 2015): maps [0, inf) to [0, 1).
float aces(float x) {
  x = std::max(x, 0.0f);
  return std::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<FILE, FileCloser>;

[[noreturn]] void png_fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

void png_error_fn(png_structp png, png_const_charp msg) {
  auto* buf = static_cast<std::string*>(png_get_error_ptr(png));
  if (buf) *buf = msg;
  png_longjmp(png, 1);
}
void png_warning_fn(png_structp, png_const_charp) {}
}  // namespace

Image8 tone_map(const ImageF& image, float exposure) {
  Image8 out(image.width, image.height);
  for (size_t i = 0; i < image.rgb.size(); ++i) {
    const float v = linear_to_srgb(aces(image.rgb[i] * exposure));
    out.rgb[i] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
  }
  return out;
}

namespace {
// libpng's output goes to the stream write_atomic hands over; a failed write is a libpng error,
// so it ends in the same longjmp as every other.
void png_write_to_stream(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::ostream*>(png_get_io_ptr(png));
  if (!out->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length)))
    png_error(png, "write failed");
}
void png_flush_stream(png_structp png) {
  static_cast<std::ostream*>(png_get_io_ptr(png))->flush();
}

// Encodes the image into `out`; returns libpng's message on failure, empty on success.
std::string encode_png(std::ostream& out, const Image8& image) {
  std::string message;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, png_error_fn, png_warning_fn);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, nullptr);
    return "libpng could not start";
  }
  volatile bool ok = false;
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_set_write_fn(png, &out, png_write_to_stream, png_flush_stream);
    png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y)
      png_write_row(png, const_cast<png_bytep>(image.at(0, y)));
    png_write_end(png, info);
    ok = true;
  }
  png_destroy_write_struct(&png, &info);
  return ok ? std::string() : "PNG write failed: " + (message.empty() ? "unknown" : message);
}
}  // namespace

void write_png(const std::string& path, const Image8& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
    png_fail(path, "refusing to write an empty or inconsistent image");
  io::write_atomic(path, [&](std::ostream& out) {
    const std::string failure = encode_png(out, image);
    if (!failure.empty()) throw io::IoError(path + ": " + failure);
  });
}

namespace {
// Limits of a PNG to read: the renderer's largest frame is 8192 x 8192; deflate expands a byte
// to at most 1032 (RFC 1951: a 258-byte match in about 2 bits), so a header claiming more raw
// bytes than that times the file's size describes data the file cannot hold.
constexpr png_uint_32 kMaxPngSide = 65536;
constexpr double kMaxPngPixels = 1 << 28;
constexpr double kMaxDeflateRatio = 1032.0;

// The header, with libpng's transformations to 8-bit RGB for every legal PNG (palette, grey,
// alpha, 1-16 bits, Adam7); false after a libpng error (message set by png_error_fn).
bool read_png_header(png_structp png, png_infop info, FILE* file, double file_bytes,
                     png_uint_32& width, png_uint_32& height) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);
  png_set_user_limits(png, kMaxPngSide, kMaxPngSide);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info);
  const png_uint_32 h = png_get_image_height(png, info);
  const double raw = (static_cast<double>(png_get_rowbytes(png, info)) + 1.0) * h;
  if (raw > kMaxDeflateRatio * file_bytes)
    png_error(png, "the header claims more pixel data than the file can hold");
  if (w == 0 || h == 0 || static_cast<double>(w) * h > kMaxPngPixels)
    png_error(png, "unsupported image size");
  png_set_expand(png);
#ifdef PNG_READ_SCALE_16_TO_8_SUPPORTED
  png_set_scale_16(png);
#else
  png_set_strip_16(png);
#endif
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<size_t>(w) * 3)
    png_error(png, "unexpected pixel layout");
  width = w;
  height = h;
  return true;
}

bool read_png_pixels(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}
}  // namespace

Image8 read_png(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    png_fail(path, std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) png_fail(path, "is a folder, not a PNG file");
  if (!S_ISREG(st.st_mode))
    png_fail(path, "is not a regular file (a FIFO or device is never read)");
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) png_fail(path, std::string("cannot open: ") + std::strerror(errno));
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, file.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    png_fail(path, "not a PNG file");
  std::string message;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &message, png_error_fn, png_warning_fn);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    png_fail(path, "libpng could not start");
  }
  // Everything with a destructor lives outside the setjmp scopes (longjmp skips destructors).
  png_uint_32 w = 0, h = 0;
  Image8 out;
  std::vector<png_bytep> rows;
  bool ok = read_png_header(png, info, file.get(), static_cast<double>(st.st_size), w, h);
  if (ok) {
    out = Image8(static_cast<int>(w), static_cast<int>(h));
    rows.resize(h);
    for (png_uint_32 y = 0; y < h; ++y) rows[y] = out.at(0, static_cast<int>(y));
    ok = read_png_pixels(png, rows.data());
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) png_fail(path, "corrupt PNG: " + message);
  return out;
}

}  // namespace wcsph::render
