// The solver's deterministic reductions: work in fixed chunks of indices and sums in a fixed
// order, so any thread count (and any vector width) gives the same bits.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wcsph::sim {

constexpr std::size_t kChunk = 256;  // fixed work unit: results never depend on threads
// Partial sums of the pair loops: lane l takes the neighbours l, l + kLanes, ... of a list (one
// AVX-512 register of doubles; the portable build keeps the same lanes).
constexpr std::uint32_t kLanes = 8;

inline std::size_t chunk_count(std::size_t n) {
  return (n + kChunk - 1) / kChunk;
}

// f(chunk, begin, end) over fixed chunks of kChunk indices, in parallel.
template <class F>
void for_chunks(std::size_t n, F&& f) {
  const std::size_t nc = chunk_count(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nc), [&](const auto& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c)
      f(c, c * kChunk, std::min(n, (c + 1) * kChunk));
  });
}

// Sum of f(i) with fixed chunks combined in index order (bitwise independent of threads).
template <class F>
double chunked_sum(std::size_t n, F&& f) {
  std::vector<double> part(chunk_count(n), 0.0);
  for_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += f(i);
    part[c] = s;
  });
  double s = 0.0;
  for (double p : part) s += p;
  return s;
}

// Maximum of f(i) and 0.
template <class F>
double chunked_max(std::size_t n, F&& f) {
  std::vector<double> part(chunk_count(n), 0.0);
  for_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s = std::max(s, f(i));
    part[c] = s;
  });
  double s = 0.0;
  for (double p : part) s = std::max(s, p);
  return s;
}

// The kLanes partial sums of a pair loop combined in this fixed tree: the order is the source's,
// so every build and thread count gives the same bits, and a sum is not one chain of dependent
// additions.
inline double lane_sum(const double* p) {
  return ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
}
// n rounded up to whole lanes (a block's tail adds zeros).
inline std::uint32_t lane_round(std::uint32_t n) {
  return (n + kLanes - 1) & ~(kLanes - 1);
}

}  // namespace wcsph::sim
