#include "core/surface_kinematics.hpp"

#include <string>

#include "core/checks.hpp"

namespace aerorom::core {
namespace {
using Vec3 = Eigen::Vector3d;
}  // namespace

void SurfaceKinematics::validate() const {
  const Eigen::Index n = diagonal1.rows(), nm = diagonal1_modes.cols();
  if (n == 0) throw InputError("surface kinematics: no panels");
  require_size(diagonal1.cols(), 3, "surface kinematics: diagonal1 columns");
  require_size(diagonal2.rows(), n, "surface kinematics: diagonal2 rows (one per panel)");
  require_size(diagonal2.cols(), 3, "surface kinematics: diagonal2 columns");
  for (const auto* m : {&diagonal1_modes, &diagonal2_modes, &collocation_modes}) {
    require_size(m->rows(), 3 * n, "surface kinematics: mode matrix rows (3 per panel)");
    require_size(m->cols(), nm, "surface kinematics: mode matrix columns (one per mode)");
  }
  require_finite(diagonal1, "surface kinematics: diagonal1");
  require_finite(diagonal2, "surface kinematics: diagonal2");
  require_finite(diagonal1_modes, "surface kinematics: diagonal1_modes");
  require_finite(diagonal2_modes, "surface kinematics: diagonal2_modes");
  require_finite(collocation_modes, "surface kinematics: collocation_modes");
  if (!(semichord > 0) || !std::isfinite(semichord))
    throw InputError("surface kinematics: semichord must be finite and > 0 m");
  for (Eigen::Index p = 0; p < n; ++p) {
    const Vec3 d1 = diagonal1.row(p), d2 = diagonal2.row(p);
    if (!(d1.cross(d2).norm() > 1e-14 * (d1.squaredNorm() + d2.squaredNorm())))
      throw InputError("surface kinematics: reference panel " + std::to_string(p) +
                       " has parallel or zero diagonals (no normal); check the lattice");
  }
}

namespace {
// Calls f(p, d1, d2, rel) for every panel p displaced to (q, q'): its diagonals d1, d2 and the
// flow relative to its collocation point per unit U, rel = x̂ − Φc q'/b. The diagonals and
// collocation velocities of all panels come from three matrix-vector products.
template <typename F>
void for_each_displaced_panel(const SurfaceKinematics& k, const Eigen::VectorXd& q, const Eigen::VectorXd& qp, F&& f) {
  require_size(q.size(), k.n_modes(), "surface kinematics: modal displacement q");
  require_size(qp.size(), k.n_modes(), "surface kinematics: modal rate q'");
  const Eigen::VectorXd D1q = k.diagonal1_modes * q, D2q = k.diagonal2_modes * q, Vc = k.collocation_modes * qp;
  for (int p = 0; p < k.n_panels(); ++p)
    f(p, Vec3(k.diagonal1.row(p).transpose() + D1q.segment<3>(3 * p)), Vec3(k.diagonal2.row(p).transpose() + D2q.segment<3>(3 * p)),
      Vec3(Vec3::UnitX() - Vc.segment<3>(3 * p) / k.semichord));
}
}  // namespace

// Both functions run on every coupling iteration of a ROM-ROM step: the per-panel work is
// fixed-size.
Eigen::VectorXd SurfaceKinematics::normalwash(const Eigen::VectorXd& q, const Eigen::VectorXd& qp) const {
  Eigen::VectorXd w(n_panels());
  for_each_displaced_panel(*this, q, qp, [&](int p, const Vec3& d1, const Vec3& d2, const Vec3& rel) {
    const Vec3 v = d1.cross(d2);
    w(p) = -rel.dot(v) / v.norm();  // a collapsed panel gives NaN: the coupling reports it as non-finite
  });
  return w;
}

Eigen::MatrixXd SurfaceKinematics::normalwash_jacobian(const Eigen::VectorXd& q, const Eigen::VectorXd& qp) const {
  const int n = n_panels(), nm = n_modes();
  // Per panel, the 3-vectors whose dot products with a mode's D1, D2, Φc columns give J:
  // dn = (I − n nᵀ) dv / |v|, dv = dd1 × d2 + d1 × dd2, w = −rel · n; with g = ∂w/∂v,
  // g · (dd1 × d2) = dd1 · (d2 × g) and g · (d1 × dd2) = dd2 · (g × d1); ∂w/∂q' = n · Φc / b.
  Eigen::VectorXd E1(3 * n), E2(3 * n), Ec(3 * n);
  for_each_displaced_panel(*this, q, qp, [&](int p, const Vec3& d1, const Vec3& d2, const Vec3& rel) {
    const Vec3 v = d1.cross(d2);
    const double len = v.norm();
    const Vec3 nrm = v / len;
    const Vec3 g = -(rel - nrm * nrm.dot(rel)) / len;
    E1.segment<3>(3 * p) = d2.cross(g);
    E2.segment<3>(3 * p) = g.cross(d1);
    Ec.segment<3>(3 * p) = nrm / semichord;
  });
  // Then per mode, contiguous columns: the three components of each panel summed.
  Eigen::MatrixXd J(n, 2 * nm);
  Eigen::VectorXd t(3 * n);
  for (int m = 0; m < nm; ++m) {
    t = diagonal1_modes.col(m).cwiseProduct(E1) + diagonal2_modes.col(m).cwiseProduct(E2);
    J.col(m) = Eigen::Map<const Eigen::Matrix3Xd>(t.data(), 3, n).colwise().sum().transpose();
    t = collocation_modes.col(m).cwiseProduct(Ec);
    J.col(nm + m) = Eigen::Map<const Eigen::Matrix3Xd>(t.data(), 3, n).colwise().sum().transpose();
  }
  return J;
}

}  // namespace aerorom::core
