#include "aero_sysid/normalwash_arx.hpp"

#include <cmath>
#include <fmt/format.h>

#include "core/checks.hpp"
#include "core/error.hpp"
#include "core/log.hpp"

namespace aerorom::sysid {

using core::InputError;

namespace {

// q' = (b/U) q̇ enters the input map divided by the kinematics' b: the two must be the same b.
void require_kinematics_semichord(double b, const core::SurfaceKinematics& kin, const std::string& whose) {
  if (!(std::abs(b - kin.semichord) <= 1e-9 * kin.semichord))
    throw InputError(fmt::format("normalwash ARX: {} semichord b = {} m differs from the surface kinematics' b = {} m; use "
                                 "records and kinematics of the same flow model",
                                 whose, b, kin.semichord));
}

SampleInfo checked_info(SampleInfo info, const core::SurfaceKinematics& kin) {
  if (info.time_base != TimeBase::Reduced)
    throw InputError("normalwash ARX: needs the reduced time base (its input map uses q' = (b/U) q̇)");
  if (info.input_derivatives != 1)
    throw InputError(fmt::format("normalwash ARX: needs inputs u = [q; q'] (input_derivatives 1), got input_derivatives {}; "
                                 "train with --derivatives 1",
                                 info.input_derivatives));
  kin.validate();
  require_kinematics_semichord(info.semichord, kin, "the reduced time's");
  return info;
}

// [ξ; q'_l ξ for l in prod] with q' the rate half of u = [q; q'] (nm modes).
Eigen::VectorXd with_products(const Eigen::VectorXd& xi, const Eigen::VectorXd& u, int nm, const std::vector<int>& prod) {
  const Eigen::Index r = xi.size();
  Eigen::VectorXd f(r * static_cast<Eigen::Index>(1 + prod.size()));
  f.head(r) = xi;
  for (std::size_t i = 0; i < prod.size(); ++i) f.segment(r * static_cast<Eigen::Index>(i + 1), r) = u(nm + prod[i]) * xi;
  return f;
}

Eigen::VectorXd rest_normalwash(const core::SurfaceKinematics& kin) {
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(kin.n_modes());
  return kin.normalwash(z, z);
}

}  // namespace

NormalwashArxRom::NormalwashArxRom(SampleInfo info, core::SurfaceKinematics kinematics, Eigen::MatrixXd basis, ArxRom features,
                                   std::vector<int> product_modes)
    : DiscreteRom(checked_info(std::move(info), kinematics), 2 * kinematics.n_modes(), features.n_outputs()),
      kin_(std::move(kinematics)), P_(std::move(basis)), prod_(std::move(product_modes)), arx_(std::move(features)) {
  core::require_size(P_.rows(), kin_.n_panels(), "normalwash ARX: basis rows (one per panel)");
  if (P_.cols() == 0) throw InputError("normalwash ARX: empty normalwash basis");
  core::require_finite(P_, "normalwash ARX: basis");
  for (std::size_t i = 0; i < prod_.size(); ++i) {
    if (prod_[i] < 0 || prod_[i] >= kin_.n_modes())
      throw InputError(fmt::format("normalwash ARX: product mode {} is not one of the {} modes (0-based)", prod_[i], kin_.n_modes()));
    for (std::size_t j = 0; j < i; ++j)
      if (prod_[j] == prod_[i]) throw InputError(fmt::format("normalwash ARX: product mode {} given twice", prod_[i]));
  }
  core::require_size(arx_.n_inputs(), P_.cols() * static_cast<Eigen::Index>(1 + prod_.size()),
                     "normalwash ARX: inputs of the feature ARX (basis size x (1 + product modes))");
  const double orth = (P_.transpose() * P_ - Eigen::MatrixXd::Identity(P_.cols(), P_.cols())).cwiseAbs().maxCoeff();
  if (!(orth < 1e-8))
    throw InputError(fmt::format("normalwash ARX: basis columns are not orthonormal (|PᵀP − I| = {:.3g})", orth));
  if (!info_.mode_labels.empty())
    core::require_size(static_cast<Eigen::Index>(info_.mode_labels.size()), kin_.n_modes(), "normalwash ARX: mode labels");
  w0_ = rest_normalwash(kin_);
  const Eigen::MatrixXd& B0 = arx_.direct_term();
  const Eigen::Index r = P_.cols(), np = P_.rows();
  B0P_.resize(B0.rows(), np * static_cast<Eigen::Index>(1 + prod_.size()));
  for (std::size_t i = 0; i <= prod_.size(); ++i)
    B0P_.middleCols(np * static_cast<Eigen::Index>(i), np) = B0.middleCols(r * static_cast<Eigen::Index>(i), r) * P_.transpose();
  reset_state();
}

std::string NormalwashArxRom::name() const {
  return fmt::format("normalwash ARX(na={}, nb={}, r={}{})", arx_.na(), arx_.nb(), basis_size(),
                     prod_.empty() ? "" : fmt::format(", {} product mode(s)", prod_.size()));
}

Eigen::VectorXd NormalwashArxRom::features(const Eigen::VectorXd& u, Eigen::MatrixXd* jacobian) const {
  core::require_size(u.size(), n_in_, "normalwash ARX: input [q; q']");
  const int nm = kin_.n_modes(), r = basis_size();
  const Eigen::VectorXd xi = P_.transpose() * (kin_.normalwash(u.head(nm), u.tail(nm)) - w0_);
  const Eigen::VectorXd f = with_products(xi, u, nm, prod_);
  if (jacobian) {
    const Eigen::MatrixXd Jx = P_.transpose() * kin_.normalwash_jacobian(u.head(nm), u.tail(nm));
    jacobian->resize(f.size(), n_in_);
    jacobian->topRows(r) = Jx;
    for (std::size_t i = 0; i < prod_.size(); ++i) {
      auto rows = jacobian->middleRows(r * static_cast<Eigen::Index>(i + 1), r);
      rows = u(nm + prod_[i]) * Jx;
      rows.col(nm + prod_[i]) += xi;
    }
  }
  return f;
}

void NormalwashArxRom::reset_state() {
  arx_.reset_state();
  last_u_ = Eigen::VectorXd::Zero(n_in_);
}

namespace {
bool same(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return a.size() == b.size() && a == b; }
}  // namespace

const Eigen::VectorXd& NormalwashArxRom::cached_features(const Eigen::VectorXd& u) const {
  if (!same(u, f_u_)) {
    f_ = features(u);
    f_u_ = u;
  }
  return f_;
}

Eigen::VectorXd NormalwashArxRom::predict(const Eigen::VectorXd& u) const {
  last_u_ = u;
  return arx_.predict(cached_features(u));
}

void NormalwashArxRom::commit(const Eigen::VectorXd& u, const Eigen::VectorXd& y) {
  last_u_ = u;
  arx_.commit(cached_features(u), y);
}

Eigen::MatrixXd NormalwashArxRom::direct_term() const {
  if (!same(last_u_, j_u_)) {
    // B_0 ∂features/∂u without forming ∂ξ/∂u = Pᵀ ∂w/∂u: with B_0 = [B_ξ, B_1, …] over the
    // feature blocks [ξ; q'_l ξ; …], it is (B_ξ Pᵀ + Σ_l q'_l B_l Pᵀ) ∂w/∂u + Σ_l (B_l ξ) e_{q'_l}ᵀ
    // (n_out rows instead of r through the panel dimension).
    const int nm = kin_.n_modes(), r = basis_size();
    Eigen::MatrixXd C = B0P_.leftCols(kin_.n_panels());
    for (std::size_t i = 0; i < prod_.size(); ++i)
      C += last_u_(nm + prod_[i]) * B0P_.middleCols(kin_.n_panels() * static_cast<Eigen::Index>(i + 1), kin_.n_panels());
    j_ = C * kin_.normalwash_jacobian(last_u_.head(nm), last_u_.tail(nm));
    if (!prod_.empty()) {
      const Eigen::VectorXd& f = cached_features(last_u_);
      const Eigen::MatrixXd& B0 = arx_.direct_term();
      for (std::size_t i = 0; i < prod_.size(); ++i)
        j_.col(nm + prod_[i]) += B0.middleCols(r * static_cast<Eigen::Index>(i + 1), r) * f.head(r);
    }
    j_u_ = last_u_;
  }
  return j_;
}

ArxRom NormalwashArxRom::linear_part() const {
  const int nm = kin_.n_modes();
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(nm);
  const Eigen::MatrixXd J0 = P_.transpose() * kin_.normalwash_jacobian(z, z);
  std::vector<Eigen::MatrixXd> B;
  for (const auto& b : arx_.B()) B.push_back(b.leftCols(basis_size()) * J0);  // q'_l ξ is second order at rest
  return ArxRom(info_, arx_.A(), std::move(B), arx_.has_feedthrough(), arx_.structure());
}

void NormalwashArxOptions::validate() const {
  search.validate();
  if (basis_size < 0 || basis_size > 100000)
    throw InputError(fmt::format("normalwash ARX: basis size must be 0 (by tolerance) .. 100000, got {}", basis_size));
  if (!(basis_tolerance > 0 && basis_tolerance < 1))
    throw InputError(fmt::format("normalwash ARX: basis tolerance must be in (0, 1), got {}", basis_tolerance));
}

namespace {

void check_modal_data(const DataSet& d, const core::SurfaceKinematics& kin, const char* what) {
  if (d.sequences.empty()) return;
  if (d.time_base != TimeBase::Reduced)
    throw InputError(fmt::format("normalwash ARX: {} data must be in the reduced time base", what));
  if (d.input_derivatives != 1)
    throw InputError(fmt::format("normalwash ARX: {} data need inputs [q; q'] (input_derivatives 1), got {}", what,
                                 d.input_derivatives));
  require_kinematics_semichord(d.semichord, kin, fmt::format("the {} records'", what));
  if (d.n_modes() != kin.n_modes())
    throw InputError(fmt::format("normalwash ARX: {} data have {} modes but the surface kinematics {}; use the flow model's "
                                 "own modes",
                                 what, d.n_modes(), kin.n_modes()));
}

// The normalwash w − w0 of every sample (rows stacked over the sequences).
Eigen::MatrixXd normalwash_history(const Sequence& s, const core::SurfaceKinematics& kin, const Eigen::VectorXd& w0) {
  const int nm = kin.n_modes();
  Eigen::MatrixXd W(s.n_samples(), kin.n_panels());
  for (int k = 0; k < s.n_samples(); ++k) {
    const Eigen::VectorXd u = s.u.row(k).transpose();
    W.row(k) = (kin.normalwash(u.head(nm), u.tail(nm)) - w0).transpose();
  }
  core::require_finite(W, "normalwash ARX: normalwash of record '" + s.name + "' (a collapsed panel)");
  return W;
}

// normalwash_history of every sequence of d.
std::vector<Eigen::MatrixXd> normalwash_histories(const DataSet& d, const core::SurfaceKinematics& kin, const Eigen::VectorXd& w0) {
  std::vector<Eigen::MatrixXd> W;
  for (const auto& s : d.sequences) W.push_back(normalwash_history(s, kin, w0));
  return W;
}

// The same records with the features [ξ; q'_l ξ …], ξ = Pᵀ (w − w0), as inputs; W: the
// sequences' normalwash histories (normalwash_histories).
DataSet feature_data(const DataSet& d, const std::vector<Eigen::MatrixXd>& W, int nm, const Eigen::MatrixXd& P,
                     const std::vector<int>& prod) {
  DataSet f = d;
  f.input_derivatives = 0;
  f.mode_labels.clear();
  for (std::size_t l = 0; l <= prod.size(); ++l)
    for (int i = 0; i < P.cols(); ++i)
      f.mode_labels.push_back(l == 0 ? "xi" + std::to_string(i + 1)
                                     : "qp" + std::to_string(prod[l - 1] + 1) + "_xi" + std::to_string(i + 1));
  for (std::size_t i = 0; i < f.sequences.size(); ++i) {
    Sequence& s = f.sequences[i];
    const Eigen::MatrixXd X = W[i] * P;
    Eigen::MatrixXd F(X.rows(), P.cols() * static_cast<Eigen::Index>(1 + prod.size()));
    for (Eigen::Index k = 0; k < X.rows(); ++k)
      F.row(k) = with_products(X.row(k).transpose(), s.u.row(k).transpose(), nm, prod).transpose();
    s.u = F;
    s.du.resize(0, 0);
    s.ddu.resize(0, 0);
  }
  return f;
}

// Largest in-plane (chordwise/spanwise) surface speed per unit U over the records, per mode:
// max |Φc∥_l q'_l| / b at the collocation points. The UVLM's loads carry a surface-velocity term
// (v_surface · τ) ΔΓ, bilinear in q' and the circulation, outside the normalwash; it matters when
// that speed is a sizeable fraction of U (a chord-bending mode). Measured on data/flow/hale_uvlm.yaml
// (5 modes, chord 1 among them): docs/aero_sysid.md "Normalwash ARX".
Eigen::VectorXd in_plane_speed(const DataSet& d, const core::SurfaceKinematics& kin) {
  const int nm = kin.n_modes(), n = kin.n_panels();
  Eigen::VectorXd shape = Eigen::VectorXd::Zero(nm);  // largest in-plane collocation displacement per unit q_l
  for (int p = 0; p < n; ++p) {
    const Eigen::Vector3d n0 = Eigen::Vector3d(kin.diagonal1.row(p)).cross(Eigen::Vector3d(kin.diagonal2.row(p))).normalized();
    const Eigen::Matrix3d proj = Eigen::Matrix3d::Identity() - n0 * n0.transpose();
    shape = shape.cwiseMax((proj * kin.collocation_modes.middleRows(3 * p, 3)).colwise().norm().transpose());
  }
  Eigen::VectorXd rate = Eigen::VectorXd::Zero(nm);  // largest |q'_l|
  for (const auto& s : d.sequences) rate = rate.cwiseMax(s.u.rightCols(nm).cwiseAbs().colwise().maxCoeff().transpose());
  return shape.cwiseProduct(rate) / kin.semichord;
}

}  // namespace

NormalwashArxFit fit_normalwash_arx(const DataSet& train, const DataSet& validation, const core::SurfaceKinematics& kin,
                                    const NormalwashArxOptions& o) {
  o.validate();
  kin.validate();
  if (train.sequences.empty()) throw InputError("normalwash ARX: no training records");
  check_modal_data(train, kin, "training");
  check_modal_data(validation, kin, "validation");
  const Eigen::VectorXd w0 = rest_normalwash(kin);
  if (w0.cwiseAbs().maxCoeff() > 1e-6)
    core::log_warn("normalwash ARX: the surface sees normalwash at rest (up to {:.3g} of U: incidence or camber); the model "
                   "has no steady term and describes the response about that state, so records that start impulsively "
                   "(with the steady load building up) are not reproduced; give records relative to the steady solution",
                   w0.cwiseAbs().maxCoeff());
  // Modes moving the surface in its plane at more than 0.1 % of U: product features, or a warning.
  std::vector<int> prod;
  std::string names;
  const Eigen::VectorXd speed = in_plane_speed(train, kin);
  for (int m = 0; m < kin.n_modes(); ++m)
    if (speed(m) > 1e-3) {
      prod.push_back(m);
      names += fmt::format("{}{} ({:.2g} % of U)", names.empty() ? "" : ", ",
                           m < static_cast<int>(train.mode_labels.size()) ? train.mode_labels[static_cast<std::size_t>(m)]
                                                                          : "mode " + std::to_string(m + 1),
                           100 * speed(m));
    }
  if (!prod.empty() && o.in_plane_products)
    core::log_info("normalwash ARX: mode(s) {} move the surface in its own plane; their surface-velocity x circulation load "
                   "term is modelled approximately by the products q'_l xi (docs/aero_sysid.md \"Normalwash ARX\")",
                   names);
  if (!prod.empty() && !o.in_plane_products) {
    core::log_warn("normalwash ARX: the training records move the surface in its own plane (chordwise/spanwise) through {}; "
                   "the flow model's loads then carry a surface-velocity x circulation term this model does not represent "
                   "without its product features, so expect errors of that order at large rates of those modes "
                   "(docs/aero_sysid.md \"Normalwash ARX\")",
                   names);
    prod.clear();
  }
  // POD of the training normalwash: eigen-decomposition of the panel Gram matrix WᵀW.
  const std::vector<Eigen::MatrixXd> Wt = normalwash_histories(train, kin, w0);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(kin.n_panels(), kin.n_panels());
  for (const auto& W : Wt) G.noalias() += W.transpose() * W;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  const Eigen::VectorXd lam = es.eigenvalues().reverse().cwiseMax(0.0);
  const double total = lam.sum();
  if (!(total > 0)) throw InputError("normalwash ARX: the training records do not move the surface (zero normalwash)");
  int r = o.basis_size;
  if (r == 0) {
    double kept = 0;
    while (r < lam.size() && (total - kept) / total > o.basis_tolerance) kept += lam(r++);
  }
  if (r > lam.size())
    throw InputError(fmt::format("normalwash ARX: basis size {} exceeds the {} panels", r, lam.size()));
  NormalwashArxFit fit;
  fit.singular_values = lam.cwiseSqrt();
  fit.discarded_energy = (total - lam.head(r).sum()) / total;
  const Eigen::MatrixXd P = es.eigenvectors().rowwise().reverse().leftCols(r);
  const DataSet ft = feature_data(train, Wt, kin.n_modes(), P, prod),
                fv = feature_data(validation, normalwash_histories(validation, kin, w0), kin.n_modes(), P, prod);
  // One candidate: fit it directly (an unstable or rank-deficient fit is then reported as such,
  // not as "no candidate"); several: the order search.
  const ArxOrderSearch& sr = o.search;
  ArxFit af;
  if (sr.na_min == sr.na_max && sr.nb_min == sr.nb_max && sr.ridges.size() <= 1) {
    ArxOptions ao = sr.base;
    ao.na = sr.na_min;
    ao.nb = sr.nb_min;
    if (!sr.ridges.empty()) ao.ridge = sr.ridges[0];
    af = fit_arx(ft, ao, fv.sequences.empty() ? nullptr : &fv);
  } else {
    ArxOrderResult best = select_arx_order(ft, fv, sr);
    fit.candidates = std::move(best.candidates);
    af = std::move(best.best);
  }
  fit.summary = af.summary;
  fit.train_one_step = af.train_one_step;
  fit.validation = af.validation;
  if (!af.rom) return fit;
  fit.rom = std::make_shared<NormalwashArxRom>(SampleInfo::from(train), kin, P, *af.rom, prod);
  fit.summary.message = fmt::format("{}: POD basis of {} of {} panels' normalwash (discarded energy {:.2e}); {}", fit.rom->name(), r,
                                    kin.n_panels(), fit.discarded_energy, fit.summary.message);
  return fit;
}

}  // namespace aerorom::sysid
