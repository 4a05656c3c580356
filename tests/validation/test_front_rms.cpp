// Front RMS against a reference table, and the reader of the table.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "validation/front_rms.h"

namespace wcsph::validation {
namespace {

const std::string kMartinMoyce =
    std::string(WCSPH_TEST_DATA_DIR) + "/martin_moyce_1952_square_front.csv";

std::vector<double> z_of(const std::vector<FrontPoint>& table, double factor = 1.0) {
  std::vector<double> z;
  for (const FrontPoint& p : table) z.push_back(factor * p.Z);
  return z;
}

TEST(FrontRms, TheShippedTableReads) {
  const auto table = read_front_table(kMartinMoyce);
  ASSERT_GE(table.size(), 15u);
  EXPECT_EQ(table.front(), (FrontPoint{0.43, 1.11}));
  for (std::size_t i = 1; i < table.size(); ++i) EXPECT_GT(table[i].T, table[i - 1].T);
}

TEST(FrontRms, ATableAgainstItselfIsZero) {
  const auto table = front_window(read_front_table(kMartinMoyce));
  const FrontRms r = front_rms(table, z_of(table));
  EXPECT_EQ(r.rms, 0.0);
  EXPECT_EQ(r.mean, 0.0);
  EXPECT_EQ(r.points, static_cast<int>(table.size()));
}

TEST(FrontRms, AUniformRelativeErrorIsItsOwnRmsAndMean) {
  const auto table = front_window(read_front_table(kMartinMoyce));
  const FrontRms r = front_rms(table, z_of(table, 1.1));
  EXPECT_NEAR(r.rms, 0.1, 1e-12);
  EXPECT_NEAR(r.mean, 0.1, 1e-12);
}

TEST(FrontRms, AlternatingErrorsCancelInTheMeanOnly) {
  const std::vector<FrontPoint> table{{0.5, 1.0}, {1.0, 2.0}, {1.5, 3.0}, {2.0, 4.0}};
  const FrontRms r = front_rms(table, {0.8, 2.4, 2.4, 4.8});  // -20 %, +20 %, -20 %, +20 %
  EXPECT_NEAR(r.rms, 0.2, 1e-12);
  EXPECT_NEAR(r.mean, 0.0, 1e-12);
  EXPECT_THROW(front_rms(table, {1.0}), std::invalid_argument);
  EXPECT_THROW(front_rms({}, {}), std::invalid_argument);
}

TEST(FrontRms, TheWindowKeepsTheRowsInsideItsBounds) {
  const std::vector<FrontPoint> table{{0.39, 1.0}, {0.4, 1.1}, {3.0, 4.0}, {3.01, 4.1}};
  const auto w = front_window(table);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].T, 0.4);
  EXPECT_EQ(w[1].T, 3.0);
  EXPECT_EQ(front_window(table, 0.0, 0.395).size(), 1u);
}

// Comments and the header are skipped; a malformed row, a Z <= 0 or no row at all is an error
// naming the source.
TEST(FrontRms, TheReaderIsStrict) {
  std::istringstream good("# source\nT,Z\n0.41,1.11\n# note\n0.84,1.44\n");
  const auto rows = parse_front_table(good, "good.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1], (FrontPoint{0.84, 1.44}));
  for (const char* bad : {"T,Z\n0.41;1.11\n", "T,Z\n0.41,-1\n", "T,Z\n0.41,nan\n", "T,Z\n"}) {
    std::istringstream in(bad);
    try {
      parse_front_table(in, "bad.csv");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
    }
  }
  try {
    read_front_table(kMartinMoyce + ".missing");
    ADD_FAILURE() << "a missing file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(".missing"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wcsph::validation
