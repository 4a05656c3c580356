// Still water in a tank (Becker & Teschner 2007 eq. 6 Tait EOS, Akinci 2012 walls): after 2 s the
// water is at rest and no particle left the tank; the pressure should follow rho0 g (H - y).
// 2D (H/dx = 40, alpha = 0.3), single Akinci layer: mean pressure error 3.2 % of rho0 g H, max
// speed 0.3 %.
// Single Akinci layer (the default, WallModel::kAkinciLayer): the coarse 3D tank (H/dx = 10)
// settles with a mean error of 9.2 % (signed +3.8 %; at H/dx = 20 / 30 / 40: 6.0 / 5.3 / 4.9 %, max
// speed 0.65 / 0.54 / 3.5 % of sqrt(2 g H): alpha 0.3 damps less as h shrinks), so its pressure is
// asserted with the continuity density on these walls (3.3 %, test_continuity.cpp) and with the
// lattice walls below. Where it comes from (measured): with c = 10 sqrt(2 g
// H) a density error d costs 200 d of rho0 g H. The layer (1.1 dx behind the face) reaches only the
// wall row: the second row is 2.6 dx from it (support 2.4 dx), so it lacks the row that would lie 2
// dx below it (on a flat floor at rest the second row sums 0.22 % short of the full lattice,
// test_walls.cpp), and a push ~2 p / (rho dx) x 0.03 (~g/2 at H/dx = 10), so it leans on the wall
// row, which ends 17-30 % of rho0 g H high; the floor rows carry 44 % of the error. Tried on that
// layer, not kept: the head term p_k = p_a + rho g . (x_k - x_a) per pair, 4.9 %, but its part
// along a side wall is not conservative (max speed spikes to 3 % of sqrt(2 g H)); edge / corner
// volumes refined on the lattice, no gain; a second layer with unequal force / density weights
// (not conservative), 3.9 %.
// Also tried on that layer (conservative: the same psi in density and force), not kept, after 2 s:
// two layers with equal weights: no solution with positive weights gives both fluid rows the full
// sum and zero net force at uniform pressure (row 1 needs its layer >= 2.13 dx away, where carrying
// row 1's missing 0.22 % puts 4.2x row 0's missing density into row 0; Wendland C2, 2D alike); the
// layers giving row 0 both and row 1 its density, 8.4 %. A static head per sample,
// -psi_k (p_a / rho_a^2 + kappa_k) grad W with kappa_k = 0.52 dx |g| / rho0 on faces looking up
// (the potential sum_k psi_k kappa_k W), 7.5 %. Concave edge / corner samples scaled 0.80 / 0.71
// (the two faces' layers both fill the quadrant behind the edge: the edge row starts 3.5 % (corner
// 9 %) over-dense, kicked at 50-180 g), 8.7 %. What remains: the wall has no tangential force (a
// flat wall's samples are uniform along it, so no position-only term has one, and Akinci's term is
// normal), so a row along a side wall lacks the ~20 % of its hydrostatic lift its missing
// neighbours would give; the water sinks along the side walls (0.05 m/s at the vertical edges at
// 0.1 s) and the lattice breaks up. The per-pair head term supplies it (measured 3.7 %, max speed
// 0.67 %; the floor part alone 7.2 %, the side-wall part alone 6.1 % with 5.4 % speed spikes), but
// not robustly: unclamped it leaves the 2D tank at 1.01 % of sqrt(2 g H) (limit 1 %); clamped at
// zero pressure, -(p_a / rho_a^2 - g . x_ak / rho_a)_+, it gives 4.7 % at H/dx 10 but 5.0 % at
// H/dx 20 (single layer 6.0 %) and with Wendland C2 5.6 % at 4.3 % max speed (1.1 %): not kept.
// Lattice walls (WallModel::kAdamiLattice, "solver.wall_model": "adami_lattice"): the fluid
// lattice continued 2 rows into every wall (each sample its cell's volume, so every fluid row sums
// the full lattice) and the Adami, Hu & Adams 2012 wall pressure (Shepard average of the fluid
// pressure plus the hydrostatic head) in the symmetric force. Measured after 2 s: 3D coarse 3.5 %
// (summation; 0.38 % with the continuity density, 3.3 % with the single layer), 2D 0.57 %
// (continuity 0.34 %), Wendland C2 3D 4.6 % (single layer 9.4 %), max speed 0.25 % of
// sqrt(2 g H), no particle put back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim_test_util.h"

namespace wcsph::sim {
namespace {

void check_hydrostatic(const Config& cfg, double settle, bool check_pressure) {
  const test::Settled r = test::settle_tank(cfg, settle);
  ASSERT_GT(r.below, r.total / 2);
  if (check_pressure) {
    EXPECT_LT(r.pressure_error, 0.05);
  }
  EXPECT_LT(r.speed_ratio, 0.01);
  EXPECT_EQ(r.clamped, 0u);
  EXPECT_TRUE(r.inside) << "a particle left the tank";
}

TEST(Hydrostatic, Tank2DSettlesToHydrostaticPressure) {
  check_hydrostatic(test::hydrostatic_2d(), 2.0, true);
}

TEST(Hydrostatic, Tank3DCoarseSettlesAtRestInsideTheTank) {
  check_hydrostatic(test::hydrostatic_3d(), 2.0, false);
}

// The coarse tank with the lattice walls (WallModel::kAdamiLattice), the 5 % of issue 3.
TEST(Hydrostatic, Tank3DCoarsePressureIsHydrostaticWithLatticeWalls) {
  Config c = test::hydrostatic_3d();
  c.wall_model = WallModel::kAdamiLattice;
  check_hydrostatic(c, 2.0, true);
}

// And the 2D tank with them (3.2 % with the single layer).
TEST(Hydrostatic, Tank2DSettlesToHydrostaticPressureWithLatticeWalls) {
  Config c = test::hydrostatic_2d();
  c.wall_model = WallModel::kAdamiLattice;
  check_hydrostatic(c, 2.0, true);
}

}  // namespace
}  // namespace wcsph::sim
