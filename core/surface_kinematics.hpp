#pragma once
// Kinematics of a thin lifting surface of quadrilateral panels moving with the structural modes,
// as a vortex-lattice boundary condition sees it (cfd/uvlm.hpp, fixed surface): the normalwash
// of the free stream and of the surface motion at each panel's collocation point,
//
//     w_p(q, q') = −(x̂ − Φc_p q' / b) · n_p(q),      n_p = (d1_p × d2_p) / |d1_p × d2_p|,
//     d1_p = d1_p⁰ + D1_p q,  d2_p = d2_p⁰ + D2_p q   (panel diagonals, linear in q),
//
// per unit free-stream speed U (the free stream is along +x; q' = (b/U) q̇ is the reduced-time
// rate, so Φc q̇ / U = Φc q' / b). w is dimensionless; it is the right-hand side of the
// fixed-surface UVLM's linear system per unit U, before the wake term. It is nonlinear in q
// through the displaced normals (exactly: a rational function of the panel slopes) and bilinear
// in (q, q') — the amplitude dependence of that flow model (docs/aero_sysid.md).
// Shared by cfd (which builds it from a lattice) and aero_sysid (whose normalwash ARX uses it as
// an exact input map), so it lives here.
// Layout: panel p's 3-vectors are rows 3p .. 3p + 2 of the mode matrices (x, y, z; global axes).
#include <Eigen/Dense>

namespace aerorom::core {

struct SurfaceKinematics {
  Eigen::MatrixXd diagonal1, diagonal2;              // n_panels x 3 reference diagonals d1⁰, d2⁰ [m]
  Eigen::MatrixXd diagonal1_modes, diagonal2_modes;  // 3 n_panels x n_modes: D1, D2 [m per unit q]
  Eigen::MatrixXd collocation_modes;                 // 3 n_panels x n_modes: Φc [m per unit q]
  double semichord = 1;                              // b [m] of the reduced time

  int n_panels() const { return static_cast<int>(diagonal1.rows()); }
  int n_modes() const { return static_cast<int>(diagonal1_modes.cols()); }
  // Sizes agree, values finite, b > 0, no degenerate reference panel; InputError naming the array.
  void validate() const;

  // w (n_panels) at modal displacement q and reduced rate q' (n_modes each).
  Eigen::VectorXd normalwash(const Eigen::VectorXd& q, const Eigen::VectorXd& qp) const;
  // ∂w/∂[q; q'] (n_panels x 2 n_modes), exact.
  Eigen::MatrixXd normalwash_jacobian(const Eigen::VectorXd& q, const Eigen::VectorXd& qp) const;
};

}  // namespace aerorom::core
