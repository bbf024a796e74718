#pragma once
// Unsteady vortex-lattice method (Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., ch. 13) for
// thin lifting surfaces moving with structural modes.
//
// Lattice: a grid of (M+1) x (N+1) corner points P(i, j), i chordwise (leading edge 0 → trailing
// edge M), j spanwise (root 0 → tip N), global axes (x downstream, y span, z up). Panel (i, j)
// carries a vortex ring whose leading segment lies on the panel's quarter chord; its collocation
// point is at three-quarter chord, mid-span; the last row's rings end a quarter panel behind the
// trailing edge. Ring (i, j) is traversed P(i,j) → P(i,j+1) → P(i+1,j+1) → P(i+1,j), so Γ > 0
// lifts (+z) for flow along +x. With `symmetric`, the mirror image about the plane y = y_root is
// included (a half wing clamped at the symmetry plane: full-span wing, symmetric motion).
//
// Motion: every lattice corner moves with the modes, P = P0 + Φ_P q, velocity Φ_P q̇ (Φ_P from a
// structure-to-aero mapping, cfd/mapping.hpp); ring corners, collocation and force points are
// fixed bilinear combinations of the panel corners, so they move consistently.
//
// Each step (to t + Δt): the wake grows by one row of rings behind the trailing-edge ring; the
// newest row carries the trailing-edge circulation of the previous step (K&P's Kutta condition:
// the vorticity shed during the step lies on the trailing-edge ring's rear segment, a quarter
// panel behind the edge — placing it one wake panel further aft instead makes φ(1) 20 % high at
// 8 chordwise panels), older rows keep theirs and are convected with the free stream
// (Prescribed) or the local velocity (Free); rows beyond the wake length are dropped. Zero normal velocity at the collocation points gives Γ.
// Loads per q∞ on each panel from the unsteady Bernoulli equation (K&P eq. 13.148):
//   Δp/q∞ = (2/U²) [ (V_t·τ_i)(Γ_ij − Γ_i−1,j)/Δc + (V_t·τ_j)(Γ_ij − Γ_i,j−1)/Δb + ∂Γ_ij/∂t ]
//   F_ij/q∞ = Δp/q∞ ΔS n_ij,      ∂Γ/∂t by second-order backward differences (BDF2)
// with V_t the kinematic velocity (free stream minus surface velocity) plus, on a deforming
// surface, the wake-induced velocity. GAF: Q_m = Σ φ_m(force point)·F/q∞, force point = the
// middle of the ring's leading (bound) segment.
//
// Surface treatment:
//   Fixed     influence coefficients on the reference geometry (factorised once, wake rows in
//             fixed positions: fast); the boundary condition uses the displaced normal and the
//             surface velocity — the small-disturbance (linear) UVLM.
//   Deforming geometry, influence matrix and wake geometry follow the motion every step.
//
// Time-step rule: the wake panel length U Δt must be between 0.75 and 1.5 chordwise panel lengths
// (at the reference chord); required_time_step() returns time_step_factor · Δx / U. U Δt = Δx is
// best: with U Δt = Δx/2 the error in C(k = 1) grows from 5 % to 8 % at 16 chordwise panels.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cfd/aero_solver.hpp"
#include "cfd/strip_theory.hpp"
#include "structure/modal_basis.hpp"

namespace aerorom::cfd {

struct UvlmOptions {
  int chordwise = 6;                     // M panels (uniform in chord fraction)
  int spanwise = 24;                     // N panels
  SpanSpacing spacing = SpanSpacing::Cosine;
  double wake_chords = 30;               // wake length in reference chords
  enum class Wake { Prescribed, Free } wake = Wake::Prescribed;
  enum class Surface { Fixed, Deforming } surface = Surface::Fixed;
  enum class Mapping { Beam, Rbf } mapping = Mapping::Beam;
  double rbf_radius = 0;                 // [m], 0 = automatic (cfd/mapping.hpp)
  bool symmetric = true;                 // mirror image about the root plane
  double time_step_factor = 1.0;         // U Δt / Δx_panel for required_time_step(), in [0.75, 1.5]
  double core_radius = 1e-4;             // vortex core radius, fraction of the segment length
  void validate() const;                 // InputError naming the bad option
};

// A lattice with its mode shapes, in global axes.
struct UvlmLattice {
  int M = 0, N = 0;                      // chordwise, spanwise panels
  Eigen::MatrixXd points;                // ((M+1)(N+1)) x 3 reference corners, row i*(N+1) + j
  Eigen::MatrixXd modes;                 // (3 (M+1)(N+1)) x n_modes: corner displacement per unit q
  double root_y = 0;                     // mirror plane y (with symmetric)
  double reference_semichord = 0.5;      // b [m]
  // Sizes agree, panels have non-zero area, values finite; InputError naming the panel.
  void validate() const;
};

// The wing planform on the beam reference line, meshed and mapped to the modes.
UvlmLattice wing_lattice(const structure::ModalBasis& basis, const WingGeometry& wing, const UvlmOptions& options);

class UvlmSolver : public AeroSolver {
 public:
  UvlmSolver(const structure::ModalBasis& basis, const WingGeometry& wing, const UvlmOptions& options);
  UvlmSolver(UvlmLattice lattice, const UvlmOptions& options, std::vector<std::string> labels = {});

  std::string name() const override { return "uvlm"; }
  int n_modes() const override { return static_cast<int>(lat_.modes.cols()); }
  double reference_semichord() const override { return lat_.reference_semichord; }
  std::vector<std::string> mode_labels() const override;
  std::optional<double> required_time_step(const core::FlightCondition& fc) const override;

  // InputError if U <= 0 or U Δt is outside [0.75, 1.5] chordwise panel lengths (the message gives
  // the admissible Δt range).
  void reset(const core::FlightCondition& fc, double dt) override;
  Eigen::VectorXd advance(const core::ModalMotion& motion) override;
  void accept() override;
  std::unique_ptr<core::AeroModel> clone() const override;

  // Fixed surface: Q(ik) of the linearised (small-disturbance) UVLM — the exact periodic steady
  // state of this solver's own time stepping at Δt = time_step_factor Δx / U (same wake length,
  // same BDF2 ∂Γ/∂t, no start-up transient). With z = e^{iωΔt} and harmonic motion q̂:
  //   (A0 + Σ_r z^−(r+1) W_r E) Γ̂ = −U (∂n/∂q q̂)·x̂ + iω (φ_colloc q̂)·n0,
  // A0 the bound influence matrix, W_r the influence of wake row r (fixed position r U Δt behind
  // the trailing-edge ring), E picks the trailing-edge row; loads as in advance(), linearised
  // about the steady state of the undisturbed lattice. Independent of U (and of fc) for this
  // incompressible model. The first call builds the influence matrices (cached, shared by
  // clones; thread-safe). Deforming surface: nullopt (use cfd::harmonic_gaf).
  std::optional<Eigen::MatrixXcd> gaf_matrix(double k, const core::FlightCondition& fc) const override;

  // Fixed surface: the boundary condition's kinematics (core/surface_kinematics.hpp) — panel
  // diagonals (c − a, b − d of the corners above) and collocation points moving with the modes,
  // so that the right-hand side per unit U before the wake term is exactly
  // SurfaceKinematics::normalwash(q, q'), panel order i N + j. Deforming surface: nullopt (its
  // influence matrices move too, so the normalwash is not its only nonlinearity).
  std::optional<core::SurfaceKinematics> surface_kinematics() const override;

  const UvlmLattice& lattice() const { return lat_; }
  const UvlmOptions& options() const { return opt_; }
  // After advance(): panel loads per q∞ (M N x 3, [m²], row i*N + j), circulations (M N).
  const Eigen::MatrixXd& panel_loads() const { return loads_; }
  const Eigen::VectorXd& circulation() const { return gam_new_; }
  // After advance(): the boundary condition's kinematic part per unit U at the collocation points,
  // −(x̂ − v_surface/U) · n (M N, row i N + j; without the wake's induced velocity). For the fixed
  // surface it equals surface_kinematics()->normalwash(q, q' = (b/U) q̇) (tests/cfd/test_uvlm.cpp).
  Eigen::VectorXd kinematic_normalwash() const { return bc_ / U_; }
  int wake_rows() const { return static_cast<int>(wgam_.rows()); }
  double chordwise_panel_length() const { return dx_; }

 private:
  struct Geometry {
    Eigen::MatrixXd P;      // corners ((M+1)(N+1)) x 3
    Eigen::MatrixXd R;      // ring corners ((M+1)(N+1)) x 3
    Eigen::MatrixXd C;      // collocation (M N) x 3
    Eigen::MatrixXd F;      // force points (M N) x 3
    Eigen::MatrixXd n;      // unit normals (M N) x 3
    Eigen::VectorXd area;   // (M N)
    Eigen::MatrixXd ti, tj; // chordwise / spanwise unit tangents (M N) x 3
    Eigen::VectorXd dc, db; // chordwise / spanwise panel lengths
  };
  Geometry geometry(const Eigen::MatrixXd& P) const;
  Eigen::Vector3d ring_velocity(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c, const Eigen::Vector3d& d) const;
  Eigen::MatrixXd bound_influence(const Geometry& g) const;
  Eigen::Vector3d wake_velocity(const Eigen::Vector3d& p, const Eigen::MatrixXd& W, const Eigen::MatrixXd& wg,
                                int first_row) const;
  Eigen::Vector3d bound_velocity(const Eigen::Vector3d& p, const Geometry& g, const Eigen::VectorXd& gam) const;
  // Influence (normal velocity at the collocation points of g, unit strengths) of wake rows
  // 0..rows-1 at fixed positions r·wake_dx behind the trailing-edge ring: n x (rows N), row r in
  // columns r N .. r N + N − 1.
  Eigen::MatrixXd fixed_wake_influence(const Geometry& g, double wake_dx, int rows) const;
  struct Linear;  // frequency-domain data of gaf_matrix()
  const Linear& linear() const;
  void require_reset(const char* what) const;
  int idx(int i, int j) const { return i * (lat_.N + 1) + j; }

  UvlmLattice lat_;
  UvlmOptions opt_;
  std::vector<std::string> labels_;
  Eigen::MatrixXd colloc_modes_, force_modes_, ring_modes_;  // bilinear maps of the corner modes
  Eigen::MatrixXd colloc_w_, force_w_, ring_w_;              // weights: (points x corners)
  double dx_ = 0;                                            // reference chordwise panel length

  // set by reset()
  bool ready_ = false;
  double U_ = 0, dt_ = 0;
  int max_rows_ = 0;
  Geometry g0_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu0_;                 // Fixed: factorised influence matrix
  Eigen::MatrixXd wake_infl_;                                // Fixed: wake influence, n x (max_rows N)
  Eigen::VectorXd wake_vec_;                                 // Fixed: wake strengths stacked like it
  // accepted state
  Eigen::MatrixXd wpts_;     // wake corner rows ((rows+1) (N+1)) x 3 (Deforming)
  Eigen::MatrixXd wgam_;     // wake strengths rows x N (row 0 newest)
  Eigen::VectorXd gam_, gam_old_;  // bound Γ at t_n and t_{n-1}
  int steps_ = 0;
  // tentative
  Eigen::MatrixXd wpts_new_, wgam_new_, loads_;
  Eigen::VectorXd gam_new_, bc_;  // bc_: −(V∞ − v_surface) · n of the last advance() [m/s]
  bool pending_ = false;
  // gaf_matrix() data, built on first use and shared by clones and copies
  struct LinearCache {
    std::mutex mutex;
    std::shared_ptr<const Linear> data;
  };
  std::shared_ptr<LinearCache> linear_cache_ = std::make_shared<LinearCache>();
};

}  // namespace aerorom::cfd
