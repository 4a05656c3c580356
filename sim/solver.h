// Solver<D>: weakly compressible SPH, one implementation for 2D and 3D behind sim::Simulation.
//   Becker & Teschner 2007, "Weakly compressible SPH for free surface flows" (SCA):
//     Tait equation eq. 6 p = B((rho/rho0)^7 - 1), B = rho0 c^2 / 7;
//     symmetric pressure force eq. 5 dv_a/dt = -sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad W_ab;
//     artificial viscosity eq. 11 (Monaghan 1992), cohesion surface tension eq. 14.
//   Akinci et al. 2012, "Versatile rigid-fluid coupling for incompressible SPH" (SIGGRAPH):
//     boundary volume eq. 4 psi_b = rho0 / sum_k W_bk, density eq. 6, pressure force eq. 10
//     -psi_b (p_a/rho_a^2) grad W_ab: exactly -dE/dx_a of the internal energy with the wall term in
//     the density sum, so the step is conservative and damping settles any state (a mirrored
//     factor 2, or a per-pair extrapolated head, is not, and pumps energy into a tank at rest);
//     friction as eq. 11-13. (WallModel::kAkinciLayer)
//   Lattice walls (WallModel::kAdamiLattice): the fluid lattice continued into the walls (cell
//     volumes, every fluid row sums the full lattice), the wall pressure of Adami, Hu & Adams 2012
//     (J. Comput. Phys. 231) eq. 27 from a gather pass over the samples near fluid, the symmetric
//     force eq. 29, and a core repulsion within 0.9 dx of a sample (see wall_pressure).
//   Continuity density: Monaghan 1992 eq. 3.3 d rho_a/dt = sum_b m_b v_ab . grad W_ab, with the
//     delta-SPH density diffusion (Molteni & Colagrossi 2009, CPC 180, eq. 9; delta = 0.1) less its
//     hydrostatic part (Fourtakas et al. 2019, Comput. Fluids 190, eq. 18); no diffusion across
//     walls. The rate is taken with the drift velocities, so rho advances like x (continuity_rate).
//   Leapfrog (kick-drift-kick), symplectic Euler (kick, drift).
// The interaction loops are templates over the kernel and the set of active terms, so a term
// that is off costs no pass, no branch and no memory. Each step: sort by cell (cell h), per chunk
// the neighbour lists then the density, then one fused force pass; the pair loops run in blocks
// of neighbours the compiler vectorises (with AVX-512, groups of eight in registers by the same
// operations) and sum in a fixed order, so any thread count and any build gives the same bits.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/kernels.h"
#include "sim/neighbor_grid.h"
#include "sim/simulation.h"

namespace wcsph::sim {

template <int D>
class Solver final : public Simulation {
 public:
  using Vec = VecD<D>;

  explicit Solver(const Config& config);

  void advance_to(double t, FrameStats& stats) override;
  double time() const override { return time_; }
  Snapshot snapshot() const override;
  FrameStats current_stats() const override;

  std::size_t fluid_count() const override { return x_.size(); }
  std::size_t boundary_count() const override { return bx_.size(); }
  double particle_mass() const override { return mass_; }
  double smoothing_length() const override { return h_; }
  double speed_of_sound() const override { return c_; }
  std::vector<std::string> active_terms() const override;
  std::size_t memory_bytes() const override;

  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

  // Time-step bounds of the current state (seconds).
  struct StepLimits {
    double cfl = 0.0, force = 0.0, viscous = 0.0;
    double min() const;
  };
  StepLimits step_limits() const;
  long steps_taken() const { return step_; }
  // Double-precision state in the current (cell-sorted) order; ids() maps to creation order.
  const std::vector<Vec>& positions() const { return x_; }
  const std::vector<Vec>& velocities() const { return v_; }
  const std::vector<std::uint32_t>& ids() const { return id_; }
  const std::vector<double>& densities() const { return rho_; }
  // Continuity only: d rho/dt of the last step (after construction: of the state at rest).
  const std::vector<double>& density_rates() const { return drho_; }
  // Boundary samples (static, cell order) and their psi = rho0 V_b.
  const std::vector<Vec>& boundary_positions() const { return bx_; }
  const std::vector<double>& boundary_psi() const { return bpsi_; }
  // Mean number of fluid + boundary neighbours per fluid particle at the last search.
  double mean_neighbors() const;
  // Tests only: caps the distances the search hands to the density sum (0: the density sum
  // computes them all from the positions, as it does where a compressed region overflows them).
  void limit_search_distances(std::size_t n) { d2_limit_ = n; }
  // Tests only: false runs the pair loops' scalar code where an AVX-512 build would evaluate
  // groups of eight neighbours in registers (the same operations, so the same bits).
  void vector_pair_loops(bool on) { vector_pairs_ = on; }

 private:
  // The search grows its lists by the candidates of a particle and trims them to the hits: an
  // allocator that leaves new elements uninitialised spares zeroing what is overwritten anyway.
  template <class T>
  struct UninitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
      using other = UninitAllocator<U>;
    };
    UninitAllocator() = default;
    template <class U>
    UninitAllocator(const UninitAllocator<U>&) noexcept {}
    template <class U>
    void construct(U* p) noexcept {
      ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... A>
    void construct(U* p, A&&... a) {
      ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
  };
  template <class T>
  using ListVec = std::vector<T, UninitAllocator<T>>;
  struct ChunkLists {
    ListVec<std::uint32_t> fluid, boundary;
  };
  // Squared pair distances of a block of particles' lists, from the search to the density sum
  // (a buffer on the stack; defined in solver.cpp).
  struct DistanceBuffer;
  // What the force loop reads of a neighbour, in one place: 64 bytes (one cache line) in 3D.
  struct alignas(D == 3 ? 64 : 16) FluidState {
    Vec x;
    double pr;  // p / rho^2
    Vec v;
    double rho;
  };
  struct BoundarySample {
    Vec x;
    double psi;  // Akinci 2012 eq. 4 volume (times rho0, times the layer's beta)
  };

  template <class F>
  void dispatch(F&& f) const;
  template <class K, bool kVisc, bool kSurf, bool kCont>
  void evaluate(const K& kernel);
  template <class K>
  void continuity_rate(const K& kernel);
  template <class K>
  void wall_pressure(const K& kernel);
  void sort_by_cell(bool accelerations);
  void search_chunk(std::size_t c, std::size_t b, std::size_t e, DistanceBuffer* d2 = nullptr);
  void step(double dt);
  void update_extrema();
  std::size_t clamp_particle(Vec& x, Vec& v) const;
  void check_finite() const;

  Config cfg_;
  double dx_, h_, mass_, rho0_, c_, B_, support2_;
  double visc_coef_ = 0.0, kappa_ = 0.0;  // 2 alpha h c; cohesion kappa
  Vec g_, tank_lo_, tank_hi_, tie_dir_;
  std::vector<Vec> obst_lo_, obst_hi_;
  CubicSplineKernel<D> cubic_;
  WendlandC2Kernel<D> wendland_;

  // fluid particles, one array per field
  std::vector<Vec> x_, v_, a_;
  std::vector<double> rho_, p_, pr_;  // pr = p / rho^2
  std::vector<double> drho_;          // continuity only
  std::vector<std::uint32_t> id_;
  std::array<std::vector<double>, D> xc_;  // x_ by coordinate, for the candidate test

  // boundary particles (static, in cell order)
  std::vector<Vec> bx_;
  std::vector<double> bpsi_;
  std::vector<BoundarySample> bnd_;        // bx_, bpsi_ side by side for the pair loops
  std::array<std::vector<double>, D> bc_;  // bx_ by coordinate
  std::vector<std::uint8_t> bnear_;        // cells within the support of a boundary sample
  // lattice walls (WallModel::kAdamiLattice) only: p_w / rho_w^2 of the samples near fluid
  std::vector<double> bpr_;
  std::vector<std::uint8_t> bflag_;     // in a fluid particle's list this step
  std::vector<std::uint32_t> bactive_;  // the flagged samples, in index order
  UniformGrid<D> bgrid_;

  // neighbour search: grid cells of h (half the support), arrays in cell order every step
  UniformGrid<D> grid_;
  std::vector<FluidState> state_;
  std::vector<ChunkLists> chunks_;
  std::size_t d2_limit_ = static_cast<std::size_t>(-1);
  bool vector_pairs_ = true;
  std::vector<double> chunk_search_s_, chunk_total_s_;  // thread seconds per chunk
  std::vector<std::uint32_t> fbeg_, fcnt_, bbeg_, bcnt_;
  std::vector<Vec> scratch_vec_;
  std::vector<double> scratch_d_;
  std::vector<std::uint32_t> scratch_id_;

  double time_ = 0.0;
  long step_ = 0;
  double vmax_ = 0.0, amax_ = 0.0;
  std::size_t clamped_in_step_ = 0;
  static constexpr double kDelta = 0.1;          // delta-SPH diffusion coefficient (Molteni 2009)
  static constexpr double kDensityLimit = 10.0;  // a density above this x rho0 stops the run
  // lattice walls: core repulsion within kCoreRadius dx of a sample, kCoreStrength c^2 / dx
  static constexpr double kCoreRadius = 0.9, kCoreStrength = 0.5;
  double neighbor_seconds_ = 0.0;
};

}  // namespace wcsph::sim
