// A simulated surge front against a reference table (Martin & Moyce 1952 square column):
// Z = x_front / a over T = t sqrt(g / a), compared point by point as (Z_sim - Z_ref) / Z_ref.
#pragma once

#include <istream>
#include <string>
#include <vector>

namespace wcsph::validation {

// One row of the reference table.
struct FrontPoint {
  double T = 0.0, Z = 0.0;
  bool operator==(const FrontPoint&) const = default;
};

// The window of T compared: before T = 0.4 the front has barely moved (relative errors of a
// nearly still column are noise), after T = 3 the surge reaches the far wall of a 6a tank.
inline constexpr double kFrontTMin = 0.4, kFrontTMax = 3.0;

// "T,Z" rows (Z > 0) after '#' comment lines and one header line, as in
// tests/data/martin_moyce_1952_square_front.csv. A malformed row or no row throws
// std::runtime_error naming `source`.
std::vector<FrontPoint> parse_front_table(std::istream& in, const std::string& source);
// The same from a file; a file that cannot be opened throws std::runtime_error naming it.
std::vector<FrontPoint> read_front_table(const std::string& path);

// The rows with t_min <= T <= t_max, in table order.
std::vector<FrontPoint> front_window(const std::vector<FrontPoint>& table,
                                     double t_min = kFrontTMin, double t_max = kFrontTMax);

// RMS and mean of (Z_sim - Z_ref) / Z_ref over the points, in order.
struct FrontRms {
  double rms = 0.0, mean = 0.0;
  int points = 0;
};
// z_sim[i] is the simulated Z at reference[i].T. Throws std::invalid_argument on a size mismatch
// or no point.
FrontRms front_rms(const std::vector<FrontPoint>& reference, const std::vector<double>& z_sim);

}  // namespace wcsph::validation
