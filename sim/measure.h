// Measurements on a particle snapshot, shared by the solver's tests and `wcsph study`.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <istream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/simulation.h"

namespace wcsph::sim {

// Front of a surge (Martin & Moyce 1952): the largest x of a fluid particle that has another
// fluid particle within r, so a lone splash droplet is not the front. With no such particle, the
// largest x. Brute force over pairs, taken in order of decreasing x (ties by index).
inline double surge_front(const Snapshot& s, double r) {
  const double r2 = r * r;
  std::vector<std::size_t> order(s.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return s.x[i] != s.x[j] ? s.x[i] > s.x[j] : i < j;
  });
  for (std::size_t i : order) {
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (j == i) continue;
      const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
      if (dx * dx + dy * dy + dz * dz < r2) return s.x[i];
    }
  }
  return s.size() ? static_cast<double>(s.x[order[0]]) : 0.0;
}

// Front measurements "T,Z" (Z > 0), after '#' comment lines and one header line, as in
// martin_moyce_1952_square_front.csv; a malformed row or no row throws runtime_error naming
// `source`. The caller opens the file (sim/ does no file I/O of its own).
inline std::vector<std::pair<double, double>> parse_front_rows(std::istream& in,
                                                               const std::string& source) {
  std::vector<std::pair<double, double>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::istringstream ls(line);
    double t = 0, z = 0;
    char comma = 0;
    if (!(ls >> t >> comma >> z) || comma != ',' || !std::isfinite(t) || !std::isfinite(z) ||
        z <= 0.0)
      throw std::runtime_error(source + ": expected \"T,Z\" rows with Z > 0, got \"" + line + "\"");
    rows.emplace_back(t, z);
  }
  if (rows.empty()) throw std::runtime_error(source + ": no data rows");
  return rows;
}

}  // namespace wcsph::sim
