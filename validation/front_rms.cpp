#include "validation/front_rms.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wcsph::validation {

std::vector<FrontPoint> parse_front_table(std::istream& in, const std::string& source) {
  std::vector<FrontPoint> rows;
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
    rows.push_back({t, z});
  }
  if (rows.empty()) throw std::runtime_error(source + ": no data rows");
  return rows;
}

std::vector<FrontPoint> read_front_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the front reference table");
  return parse_front_table(in, path);
}

std::vector<FrontPoint> front_window(const std::vector<FrontPoint>& table, double t_min,
                                     double t_max) {
  std::vector<FrontPoint> w;
  for (const FrontPoint& p : table)
    if (p.T >= t_min && p.T <= t_max) w.push_back(p);
  return w;
}

FrontRms front_rms(const std::vector<FrontPoint>& reference, const std::vector<double>& z_sim) {
  if (reference.size() != z_sim.size())
    throw std::invalid_argument("front_rms: " + std::to_string(z_sim.size()) +
                                " simulated fronts for " + std::to_string(reference.size()) +
                                " reference points");
  if (reference.empty()) throw std::invalid_argument("front_rms: no reference point");
  double sum2 = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const double rel = (z_sim[i] - reference[i].Z) / reference[i].Z;
    sum2 += rel * rel;
    sum += rel;
  }
  FrontRms r;
  r.points = static_cast<int>(reference.size());
  r.rms = std::sqrt(sum2 / r.points);
  r.mean = sum / r.points;
  return r;
}

}  // namespace wcsph::validation
