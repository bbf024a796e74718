// Normalwash ARX (aero_sysid/normalwash_arx.hpp): ξ = Pᵀ (w(q, q') − w(0, 0)), an ARX in ξ.
//
// Reference system: a NormalwashArxRom built by hand (P = I, a known stable ARX in the full
// normalwash of a 2 x 2-panel lattice with a twist and a bending mode on a plate at incidence
// (mode shapes along its normal: in-plane surface motion draws a warning, irrelevant here),
// so w(0) ≠ 0 and w is markedly nonlinear: tip slopes up to ~0.6), driven by sums of sines
// whose q' is analytic. The model class contains it (with r = n_panels, Pᵀ is invertible), so
// the fit must reproduce it to rounding: limits 1e-9 (coefficients) and 1e-10 (free-run NRMSE
// on an unseen record), far above the ~1e-13 floor of the scaled QR on these O(1)-conditioned
// data and far below any modelling error. Derivatives (direct_term) against central
// differences of advance(): h = 1e-5, O(h²) truncation ~ 1e-10, limit 1e-7 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <random>
#include <unistd.h>

#include "aero_sysid/aero_rom_io.hpp"
#include "aero_sysid/normalwash_arx.hpp"
#include "core/error.hpp"
#include "core/h5.hpp"

using namespace aerorom;
using namespace aerorom::sysid;

namespace {

using Vec3 = Eigen::Vector3d;
using ModeShape = std::function<Vec3(double x, double y)>;

constexpr double kB = 0.5;     // semichord [m] (chord 1 m)
constexpr double kU = 20;      // speed of the records [m/s]
constexpr double kDs = 0.2;    // reduced step
constexpr double kX0 = 0.3;    // twist axis [m]
constexpr double kIncidence = 0.05;  // reference surface z = −0.05 x (nose up ~2.9°)

// M x N lattice on [0, 2b] x [0, span] (corners and panel order as cfd/uvlm.cpp: p = i N + j,
// d1 = c − a, d2 = b − d), collocation at 3/4 panel chord, mid-span.
core::SurfaceKinematics lattice(int M, int N, double span, const std::vector<ModeShape>& modes) {
  const int n = M * N, nm = static_cast<int>(modes.size());
  core::SurfaceKinematics k;
  k.semichord = kB;
  k.diagonal1.resize(n, 3);
  k.diagonal2.resize(n, 3);
  k.diagonal1_modes.resize(3 * n, nm);
  k.diagonal2_modes.resize(3 * n, nm);
  k.collocation_modes.resize(3 * n, nm);
  auto pt = [&](int i, int j) {
    const double x = 2 * kB * i / M;
    return Vec3(x, span * j / N, -kIncidence * x);
  };
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < N; ++j) {
      const int p = i * N + j;
      const Vec3 a = pt(i, j), b = pt(i, j + 1), c = pt(i + 1, j + 1), d = pt(i + 1, j);
      k.diagonal1.row(p) = (c - a).transpose();
      k.diagonal2.row(p) = (b - d).transpose();
      const double xc = a.x() + 0.75 * (d.x() - a.x()), yc = 0.5 * (a.y() + b.y());
      for (int m = 0; m < nm; ++m) {
        const ModeShape& f = modes[static_cast<std::size_t>(m)];
        k.diagonal1_modes.block(3 * p, m, 3, 1) = f(c.x(), c.y()) - f(a.x(), a.y());
        k.diagonal2_modes.block(3 * p, m, 3, 1) = f(b.x(), b.y()) - f(d.x(), d.y());
        k.collocation_modes.block(3 * p, m, 3, 1) = f(xc, yc);
      }
    }
  return k;
}

// Mode shapes along the reference surface's normal (no in-plane surface motion).
const Vec3 kNormal = Vec3(kIncidence, 0, 1).normalized();
const ModeShape kTwist = [](double x, double y) { return Vec3(-(x - kX0) * (1 + y) * kNormal); };
const ModeShape kBend = [](double x, double y) { return Vec3((0.3 + y * y + 0.1 * x * y) * kNormal); };
const ModeShape kCamber = [](double x, double) { return Vec3(x * (1 - x) * kNormal); };

core::SurfaceKinematics kinematics() { return lattice(2, 2, 1.0, {kTwist, kBend}); }

SampleInfo sample_info() {
  SampleInfo info;
  info.time_base = TimeBase::Reduced;
  info.step = kDs;
  info.semichord = kB;
  info.trained = {kU, 1.225, 0};
  info.mode_labels = {"twist", "bend"};
  info.input_derivatives = 1;
  return info;
}

// The reference: y_k = A1 y_{k−1} + A2 y_{k−2} + Σ_{j=0..2} B_j (w_{k−j} − w0), 2 outputs,
// diagonal A (poles of modulus √0.6 and √0.4).
NormalwashArxRom reference_model() {
  const core::SurfaceKinematics k = kinematics();
  SampleInfo fi = sample_info();
  fi.input_derivatives = 0;
  fi.mode_labels.clear();
  std::vector<Eigen::MatrixXd> A{Eigen::Vector2d(1.5, 1.2).asDiagonal(), Eigen::Vector2d(-0.6, -0.4).asDiagonal()};
  Eigen::MatrixXd B0(2, 4), B1(2, 4), B2(2, 4);
  B0 << 1.0, -0.5, 0.8, 0.3, -0.2, 0.6, 0.1, -0.4;
  B1 << -0.3, 0.7, 0.2, -0.6, 0.5, -0.1, 0.4, 0.3;
  B2 << 0.2, 0.1, -0.4, 0.5, -0.3, 0.2, 0.6, -0.1;
  ArxRom features(fi, A, {B0, B1, B2}, true, ArxStructure::Diagonal);
  return NormalwashArxRom(sample_info(), k, Eigen::MatrixXd::Identity(k.n_panels(), k.n_panels()), features);
}

// q_m(s) = amp Σ_l c_l sin(k_l s + φ_l) (4 random components per mode, k in [0.05, 0.6]),
// q' = dq/ds analytic, q'' too. n samples at s = k Δs.
struct Motion {
  Eigen::MatrixXd q, qp, qpp;
};
Motion sines(int n, double amp, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> kd(0.05, 0.6), ph(0, 2 * M_PI), cd(0.5, 1.0);
  Motion m{Eigen::MatrixXd::Zero(n, 2), Eigen::MatrixXd::Zero(n, 2), Eigen::MatrixXd::Zero(n, 2)};
  for (int c = 0; c < 2; ++c)
    for (int l = 0; l < 4; ++l) {
      const double k = kd(gen), phi = ph(gen), a = amp * cd(gen) / 4;
      for (int i = 0; i < n; ++i) {
        const double s = kDs * i;
        m.q(i, c) += a * std::sin(k * s + phi);
        m.qp(i, c) += a * k * std::cos(k * s + phi);
        m.qpp(i, c) -= a * k * k * std::sin(k * s + phi);
      }
    }
  return m;
}
Eigen::MatrixXd input_of(const Motion& m) {
  Eigen::MatrixXd u(m.q.rows(), 4);
  u << m.q, m.qp;
  return u;
}

// A GAF record of the reference driven by `m` (physical time at U, b; q̇ = (U/b) q').
GafRecord record(NormalwashArxRom& ref, const Motion& m, const std::string& signal) {
  GafRecord r;
  const Eigen::Index n = m.q.rows();
  const double f = kU / kB;
  r.time = Eigen::VectorXd::LinSpaced(n, 0, kDs / f * static_cast<double>(n - 1));
  r.q = m.q;
  r.qdot = m.qp * f;
  r.qddot = m.qpp * (f * f);
  r.gaf = ref.simulate(input_of(m));
  r.condition = {kU, 1.225, 0};
  r.semichord = kB;
  r.mode_labels = {"twist", "bend"};
  r.model = "normalwash-arx-reference";
  r.signal = signal;
  return r;
}

struct Data {
  DataSet train, validation, unseen;
  Motion unseen_motion;
};
Data data(NormalwashArxRom& ref) {
  Data d;
  d.train = with_derivative_inputs(
      make_dataset({record(ref, sines(500, 0.15, 1), "amp 0.15"), record(ref, sines(500, 0.35, 2), "amp 0.35"),
                    record(ref, sines(500, 0.6, 3), "amp 0.6")}),
      1);
  d.validation = with_derivative_inputs(make_dataset({record(ref, sines(400, 0.5, 4), "validation")}), 1);
  d.unseen_motion = sines(600, 0.55, 5);
  d.unseen = with_derivative_inputs(make_dataset({record(ref, d.unseen_motion, "unseen")}), 1);
  return d;
}

NormalwashArxOptions exact_orders() {
  NormalwashArxOptions o;
  o.search.na_min = o.search.na_max = 2;
  o.search.nb_min = o.search.nb_max = 2;
  o.basis_size = 4;  // all panels: Pᵀ invertible, the reference is in the model class
  return o;
}

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }
double nrmse(const Eigen::MatrixXd& model, const Eigen::MatrixXd& record) {
  return std::sqrt((model - record).squaredNorm() / record.squaredNorm());
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}
#define EXPECT_ERROR_NAMES(stmt, needle)                                                            \
  do {                                                                                              \
    const std::string msg_ = error_of([&] { stmt; });                                               \
    EXPECT_NE(msg_.find(needle), std::string::npos) << "expected an InputError naming `" << needle \
                                                    << "`, got `" << msg_ << "`";                  \
  } while (0)

std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("aerorom_nwarx_" + std::to_string(::getpid()) + "_" + name)).string();
}

}  // namespace

// Reference: the exact model of the same class (header comment); an unseen record at a
// different amplitude and frequencies, free run from rest.
TEST(NormalwashArx, RecoversAKnownModelExactly) {
  NormalwashArxRom ref = reference_model();
  const Data d = data(ref);
  const NormalwashArxFit f = fit_normalwash_arx(d.train, d.validation, ref.kinematics(), exact_orders());
  ASSERT_TRUE(f.summary.ok()) << f.summary.message;
  ASSERT_TRUE(f.rom);
  EXPECT_EQ(f.rom->basis_size(), 4);
  EXPECT_EQ(f.rom->feature_arx().na(), 2);
  EXPECT_EQ(f.rom->feature_arx().nb(), 2);
  EXPECT_LT(f.discarded_energy, 1e-14);
  const Eigen::MatrixXd& P = f.rom->basis();
  EXPECT_LT((P.transpose() * P - Eigen::MatrixXd::Identity(4, 4)).cwiseAbs().maxCoeff(), 1e-12);
  // features(): ξ = Pᵀ (w(u) − w(0)), zero at rest although w(0) ≠ 0 (the plate at incidence).
  const core::SurfaceKinematics& kin = ref.kinematics();
  const Eigen::VectorXd z2 = Eigen::VectorXd::Zero(2), u1 = (Eigen::VectorXd(4) << 0.2, -0.3, 0.1, 0.05).finished();
  EXPECT_GT(kin.normalwash(z2, z2).norm(), 0.01);
  EXPECT_EQ(f.rom->features(Eigen::VectorXd::Zero(4)).norm(), 0.0);
  EXPECT_LT((f.rom->features(u1) - P.transpose() * (kin.normalwash(u1.head(2), u1.tail(2)) - kin.normalwash(z2, z2))).norm(),
            1e-15);
  // The fitted ARX in ξ = Pᵀ(w − w0) is the reference's in w − w0: A_i equal, B_j Pᵀ = B_j^ref.
  double eA = 0, eB = 0;
  for (int i = 0; i < 2; ++i) eA += rel(f.rom->feature_arx().A()[i], ref.feature_arx().A()[i]);
  for (int j = 0; j < 3; ++j) eB += rel(f.rom->feature_arx().B()[j] * P.transpose(), ref.feature_arx().B()[j]);
  const Eigen::MatrixXd y = f.rom->simulate(input_of(d.unseen_motion));
  const double e_unseen = nrmse(y, d.unseen.sequences[0].y);
  std::printf("normalwash ARX exact recovery: singular values of the training normalwash %s; coefficient errors A %.2e "
              "B %.2e; validation NRMSE %.2e %.2e; unseen record NRMSE %.2e\n",
              [&] {
                std::string s;
                for (Eigen::Index i = 0; i < f.singular_values.size(); ++i) s += (i ? " " : "") + std::to_string(f.singular_values(i));
                return s;
              }()
                  .c_str(),
              eA, eB, f.validation[0].nrmse, f.validation[1].nrmse, e_unseen);
  EXPECT_LT(eA, 1e-9);
  EXPECT_LT(eB, 1e-9);
  EXPECT_LT(max_nrmse(f.validation), 1e-10);
  EXPECT_LT(e_unseen, 1e-10);
  // The records are in the nonlinear regime: the linearisation about rest misses them by far
  // more than the fit's error (so the test above is not passed by a linear model).
  const double e_lin = nrmse(ref.linear_part().simulate(input_of(d.unseen_motion)), d.unseen.sequences[0].y);
  std::printf("  linear part of the reference on the unseen record: NRMSE %.3f\n", e_lin);
  EXPECT_GT(e_lin, 1e-2);

  // Order search (na 1..3, nb 0..3): the exact orders are the most parsimonious exact model.
  NormalwashArxOptions o = exact_orders();
  o.search.na_min = 1;
  o.search.na_max = 3;
  o.search.nb_min = 0;
  o.search.nb_max = 3;
  const NormalwashArxFit g = fit_normalwash_arx(d.train, d.validation, ref.kinematics(), o);
  ASSERT_TRUE(g.summary.ok()) << g.summary.message;
  std::printf("  order search: chose %s, validation NRMSE %.2e\n", g.rom->name().c_str(), max_nrmse(g.validation));
  EXPECT_EQ(g.rom->feature_arx().na(), 2);
  EXPECT_EQ(g.rom->feature_arx().nb(), 2);
  EXPECT_LT(max_nrmse(g.validation), 1e-10);
  // Basis by energy tolerance: the smallest r whose discarded energy share is <= the tolerance.
  NormalwashArxOptions t = exact_orders();
  t.basis_size = 0;
  t.basis_tolerance = 0.5;
  const NormalwashArxFit h = fit_normalwash_arx(d.train, d.validation, ref.kinematics(), t);
  const Eigen::VectorXd lam = f.singular_values.array().square();
  int r_expected = 0;
  while ((lam.sum() - lam.head(r_expected).sum()) / lam.sum() > 0.5) ++r_expected;
  ASSERT_TRUE(h.rom);
  EXPECT_EQ(h.rom->basis_size(), r_expected);
  EXPECT_LE(h.discarded_energy, 0.5);
  EXPECT_NEAR(h.discarded_energy, (lam.sum() - lam.head(r_expected).sum()) / lam.sum(), 1e-12);
}

// Reference: the linearisation of w about rest is exact to first order, so the linear part's
// output differs from the full model's by O(amplitude²): halving the amplitude quarters the
// difference (ratio 4 within 5 %, the O(amplitude³) remainder at these amplitudes).
TEST(NormalwashArx, LinearPartIsTheFirstOrderModel) {
  NormalwashArxRom ref = reference_model();
  const ArxRom lin = ref.linear_part();
  EXPECT_EQ(lin.n_inputs(), 4);
  EXPECT_EQ(lin.sample_info().input_derivatives, 1);
  EXPECT_EQ(lin.na(), 2);
  EXPECT_EQ(lin.nb(), 2);
  ASSERT_TRUE(ref.linear_realization());
  const Motion m = sines(300, 1.0, 9);
  auto gap = [&](double eps) {
    const Eigen::MatrixXd u = eps * input_of(m);
    const Eigen::MatrixXd yf = ref.simulate(u);
    const Eigen::MatrixXd yl = ArxRom(lin).simulate(u);
    return std::pair{(yf - yl).norm(), yf.norm()};
  };
  const auto [e1, y1] = gap(1e-2);
  const auto [e2, y2] = gap(5e-3);
  const auto [e3, y3] = gap(1e-4);
  std::printf("normalwash ARX linear part: |y − y_lin|/|y| = %.2e (amp 1e-2), %.2e (5e-3), %.2e (1e-4); ratio %.4f\n", e1 / y1,
              e2 / y2, e3 / y3, e1 / e2);
  EXPECT_NEAR(e1 / e2, 4.0, 0.2);
  EXPECT_LT(e3 / y3, 1e-3);
  EXPECT_GT(e1 / y1, 1e-5);  // the nonlinearity is there, far above rounding (so the ratio means something)
  // The linear realization is the linear part's.
  const auto ss = ref.linear_realization();
  const auto ssl = lin.linear_realization();
  ASSERT_TRUE(ssl);
  EXPECT_EQ((ss->D - ssl->D).norm(), 0.0);
}

// Reference: central differences of advance() (header comment) at a non-zero state reached by
// five accepted steps, with the input u = [q; (b/U) q̇] built from the motion at speed U.
TEST(NormalwashArx, DirectTermMatchesCentralDifferencesOfAdvance) {
  NormalwashArxRom rom = reference_model();
  const core::FlightCondition fc{kU, 1.225, 0};
  const double dt = *rom.required_time_step(fc);
  EXPECT_NEAR(dt, kDs * kB / kU, 1e-15);
  rom.reset(fc, dt);
  const Motion m = sines(8, 0.5, 21);
  auto motion = [&](int k) {
    return core::ModalMotion{m.q.row(k).transpose(), m.qp.row(k).transpose() * (kU / kB), m.qpp.row(k).transpose() * 0.0};
  };
  for (int k = 0; k < 5; ++k) {
    rom.advance(motion(k));
    rom.accept();
  }
  const core::ModalMotion base = motion(5);
  const double h = 1e-5;
  Eigen::MatrixXd Dfd(2, 4);
  for (int c = 0; c < 4; ++c) {
    core::ModalMotion a = base, b = base;
    if (c < 2) {
      a.q(c) += h;
      b.q(c) -= h;
    } else {
      a.qdot(c - 2) += h * kU / kB;  // u = q' = (b/U) q̇ moves by h
      b.qdot(c - 2) -= h * kU / kB;
    }
    const Eigen::VectorXd ya = rom.advance(a), yb = rom.advance(b);
    Dfd.col(c) = (ya - yb) / (2 * h);
  }
  const Eigen::VectorXd y = rom.advance(base);
  const Eigen::MatrixXd D = rom.direct_term();
  const double err = (D - Dfd).cwiseAbs().maxCoeff() / D.cwiseAbs().maxCoeff();
  const Eigen::MatrixXd D0 = rom.linear_part().direct_term();
  std::printf("normalwash ARX direct term vs central differences of advance(): %.2e relative; |D − D(rest)|/|D(rest)| = %.3f\n",
              err, (D - D0).norm() / D0.norm());
  EXPECT_LT(err, 1e-7);
  // At this state it is not the linearisation about rest (the Jacobian of w moves with q:
  // by a few % of |D|, 10⁵ times the difference error above).
  EXPECT_GT((D - D0).norm(), 0.01 * D0.norm());
  // feedthrough(): the same, per unit q̇ for the rate columns.
  const core::Feedthrough ft = rom.feedthrough();
  EXPECT_LT((ft.dq - D.leftCols(2)).norm(), 1e-15 * D.norm());
  EXPECT_LT((ft.dqdot - D.rightCols(2) * (kB / kU)).norm(), 1e-15 * D.norm());
  EXPECT_EQ(ft.dqddot.norm(), 0.0);
  // accept() commits the last advance (the base motion): the next step equals a free run.
  rom.accept();
  const Eigen::VectorXd y6 = rom.advance(motion(6));
  NormalwashArxRom fresh = reference_model();
  const Eigen::MatrixXd yrun = fresh.simulate(input_of(Motion{m.q.topRows(7), m.qp.topRows(7), m.qpp.topRows(7)}));
  EXPECT_LT((y6 - yrun.row(6).transpose()).norm(), 1e-13 * yrun.norm());
  EXPECT_LT((y - yrun.row(5).transpose()).norm(), 1e-13 * yrun.norm());
}

namespace {
// Writes a normalwash_arx file by hand (the layout of aero_rom_io.hpp) from `rom`, with the
// basis, its size attribute and diagonal2 replaceable — to damage one thing at a time.
void write_by_hand(const std::string& path, const NormalwashArxRom& rom, const Eigen::MatrixXd& basis, long long basis_size,
                   const Eigen::MatrixXd& diagonal2) {
  auto f = core::h5::File::create(path);
  const SampleInfo& s = rom.sample_info();
  f.set_format("aerorom.aero_rom", 1);
  f.attr("/", "type", std::string("normalwash_arx"));
  f.attr("/", "name", rom.name());
  f.attr("/", "n_inputs", static_cast<long long>(rom.n_modes()));
  f.attr("/", "n_outputs", static_cast<long long>(rom.n_outputs()));
  f.attr("/", "time_base", std::string("reduced"));
  f.attr("/", "step", s.step);
  f.attr("/", "semichord", s.semichord);
  f.attr("/", "trained_speed", s.trained.speed);
  f.attr("/", "trained_density", s.trained.density);
  f.attr("/", "trained_mach", s.trained.mach);
  f.attr("/", "training", std::string("by hand"));
  f.attr("/", "input_derivatives", 1LL);
  f.write("/mode_labels", s.mode_labels);
  const std::string g = "/normalwash_arx";
  const ArxRom& a = rom.feature_arx();
  f.create_group(g);
  f.attr(g, "na", static_cast<long long>(a.na()));
  f.attr(g, "nb", static_cast<long long>(a.nb()));
  f.attr(g, "feedthrough", static_cast<long long>(a.has_feedthrough()));
  f.attr(g, "structure", std::string(a.structure() == ArxStructure::Diagonal ? "diagonal" : "full"));
  auto stack = [](const std::vector<Eigen::MatrixXd>& m) {
    Eigen::MatrixXd o(m[0].rows() * static_cast<Eigen::Index>(m.size()), m[0].cols());
    for (std::size_t i = 0; i < m.size(); ++i) o.middleRows(static_cast<Eigen::Index>(i) * m[0].rows(), m[0].rows()) = m[i];
    return o;
  };
  f.write(g + "/A", stack(a.A()));
  f.write(g + "/B", stack(a.B()));
  f.attr(g, "basis_size", basis_size);
  f.attr(g, "n_panels", static_cast<long long>(rom.kinematics().n_panels()));
  f.write(g + "/basis", basis);
  f.write(g + "/diagonal1", rom.kinematics().diagonal1);
  f.write(g + "/diagonal2", diagonal2);
  f.write(g + "/diagonal1_modes", rom.kinematics().diagonal1_modes);
  f.write(g + "/diagonal2_modes", rom.kinematics().diagonal2_modes);
  f.write(g + "/collocation_modes", rom.kinematics().collocation_modes);
  f.commit();
}

Eigen::MatrixXd read_and_run(const std::string& path, const Eigen::MatrixXd& u) {
  auto back = read_aero_rom(path);
  auto* nw = dynamic_cast<NormalwashArxRom*>(back.get());
  if (!nw) throw std::runtime_error("not a normalwash ARX");
  return nw->simulate(u);
}
}  // namespace

// Reference: the file stores every double as written, so the read-back ROM's outputs equal
// the original's (limit 1e-15 relative, i.e. bit-for-bit up to one ulp); damaged files are
// refused with an InputError naming the array or attribute (aero_rom_io.hpp layout).
TEST(NormalwashArx, Hdf5RoundTripAndDamagedFiles) {
  NormalwashArxRom ref = reference_model();
  const Data d = data(ref);
  const NormalwashArxFit f = fit_normalwash_arx(d.train, d.validation, ref.kinematics(), exact_orders());
  ASSERT_TRUE(f.rom);
  const NormalwashArxRom& rom = *f.rom;
  const Eigen::MatrixXd u = input_of(d.unseen_motion);
  const Eigen::MatrixXd y = NormalwashArxRom(rom).simulate(u);

  const std::string path = tmp("roundtrip.h5");
  write_aero_rom(path, rom, "unit test");
  {
    auto back = read_aero_rom(path);
    EXPECT_EQ(aero_rom_type(*back), "normalwash_arx");
    EXPECT_EQ(back->name(), rom.name());
    auto* nw = dynamic_cast<NormalwashArxRom*>(back.get());
    ASSERT_NE(nw, nullptr);
    EXPECT_EQ(nw->basis_size(), rom.basis_size());
    EXPECT_EQ(nw->sample_info().input_derivatives, 1);
    EXPECT_EQ(nw->sample_info().mode_labels, rom.sample_info().mode_labels);
    EXPECT_EQ(nw->kinematics().semichord, rom.kinematics().semichord);
    const Eigen::MatrixXd yb = nw->simulate(u);
    std::printf("normalwash ARX HDF5 round trip: output difference %.2e relative\n", (yb - y).norm() / y.norm());
    EXPECT_LE((yb - y).norm(), 1e-15 * y.norm());
  }
  std::filesystem::remove(path);

  // The hand writer is faithful (so the failures below are due to the damage alone).
  const std::string p = tmp("by_hand.h5");
  const Eigen::MatrixXd& P = rom.basis();
  const Eigen::MatrixXd& d2 = rom.kinematics().diagonal2;
  write_by_hand(p, rom, P, P.cols(), d2);
  EXPECT_LE((read_and_run(p, u) - y).norm(), 1e-15 * y.norm());
  auto damaged = [&](const Eigen::MatrixXd& basis, long long r, const Eigen::MatrixXd& diag2) {
    write_by_hand(p, rom, basis, r, diag2);
    const std::string msg = error_of([&] { read_aero_rom(p); });
    std::filesystem::remove(p);
    return msg;
  };
  std::string msg = damaged(P.leftCols(3), 4, d2);  // basis of the wrong shape
  EXPECT_NE(msg.find("/normalwash_arx/basis is 4x3, expected 4x4"), std::string::npos) << msg;
  EXPECT_NE(msg.find(p), std::string::npos) << msg;  // names the file
  msg = damaged(P, -2, d2);  // negative basis size
  EXPECT_NE(msg.find("attribute basis_size of /normalwash_arx is -2"), std::string::npos) << msg;
  msg = damaged(P, 0, d2);  // zero basis size (at least 1)
  EXPECT_NE(msg.find("attribute basis_size of /normalwash_arx is 0"), std::string::npos) << msg;
  msg = damaged(2 * P, 4, d2);  // right shape, not orthonormal
  EXPECT_NE(msg.find("orthonormal"), std::string::npos) << msg;
  msg = damaged(P, 4, d2.topRows(3));  // a kinematics array of the wrong shape
  EXPECT_NE(msg.find("diagonal2 rows"), std::string::npos) << msg;
  Eigen::MatrixXd d2nan = d2;
  d2nan(1, 1) = std::nan("");
  msg = damaged(P, 4, d2nan);
  EXPECT_NE(msg.find("diagonal2 contains a non-finite"), std::string::npos) << msg;
}

// Reference: the documented contract (InputError naming the cause) for each misuse.
TEST(NormalwashArx, MisuseIsAnInputError) {
  NormalwashArxRom ref = reference_model();
  const core::SurfaceKinematics k = ref.kinematics();
  const std::vector<GafRecord> recs{record(ref, sines(200, 0.3, 31), "a")};
  const std::vector<GafRecord> vrecs{record(ref, sines(200, 0.3, 32), "b")};
  const DataSet train = with_derivative_inputs(make_dataset(recs), 1), val = with_derivative_inputs(make_dataset(vrecs), 1);
  const NormalwashArxOptions o = exact_orders();
  ASSERT_NO_THROW(fit_normalwash_arx(train, val, k, o));
  // Physical time base data.
  DataOptions phys;
  phys.time_base = TimeBase::Physical;
  const DataSet tp = with_derivative_inputs(make_dataset(recs, phys), 1);
  EXPECT_ERROR_NAMES(fit_normalwash_arx(tp, val, k, o), "reduced time base");
  // Inputs without q' (input_derivatives 0) or with q'' (2).
  EXPECT_ERROR_NAMES(fit_normalwash_arx(make_dataset(recs), val, k, o), "input_derivatives 1), got 0");
  EXPECT_ERROR_NAMES(fit_normalwash_arx(with_derivative_inputs(make_dataset(recs), 2), val, k, o), "input_derivatives 1), got 2");
  EXPECT_ERROR_NAMES(fit_normalwash_arx(train, make_dataset(vrecs), k, o), "validation data need inputs [q; q']");
  // Mode-count mismatch with the kinematics (3 modes, data 2).
  const core::SurfaceKinematics k3 = lattice(2, 2, 1.0, {kTwist, kBend, kCamber});
  EXPECT_ERROR_NAMES(fit_normalwash_arx(train, val, k3, o), "training data have 2 modes but the surface kinematics 3");
  // Bad options, no data, bad kinematics, a still surface.
  NormalwashArxOptions big = o;
  big.basis_size = 5;
  EXPECT_ERROR_NAMES(fit_normalwash_arx(train, val, k, big), "basis size 5 exceeds the 4 panels");
  NormalwashArxOptions neg = o;
  neg.basis_size = -1;
  EXPECT_ERROR_NAMES(fit_normalwash_arx(train, val, k, neg), "basis size must be");
  NormalwashArxOptions tol = o;
  tol.basis_size = 0;
  tol.basis_tolerance = 0;
  EXPECT_ERROR_NAMES(fit_normalwash_arx(train, val, k, tol), "basis tolerance");
  EXPECT_ERROR_NAMES(fit_normalwash_arx(DataSet{}, val, k, o), "no training records");
  core::SurfaceKinematics kb = k;
  kb.semichord = 0;
  EXPECT_ERROR_NAMES(fit_normalwash_arx(train, val, kb, o), "semichord");
  Motion still = sines(200, 0.3, 33);
  still.q.setZero();
  still.qp.setZero();
  still.qpp.setZero();
  const DataSet ts = with_derivative_inputs(make_dataset({record(ref, still, "still")}), 1);
  EXPECT_ERROR_NAMES(fit_normalwash_arx(ts, val, k, o), "do not move the surface");

  // Constructor.
  const ArxRom& fa = ref.feature_arx();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(4, 4);
  EXPECT_NO_THROW(NormalwashArxRom(sample_info(), k, I, fa));
  Eigen::MatrixXd skew = I;
  skew(0, 1) = 1e-3;
  EXPECT_ERROR_NAMES(NormalwashArxRom(sample_info(), k, skew, fa), "not orthonormal");
  EXPECT_ERROR_NAMES(NormalwashArxRom(sample_info(), k, 2 * I, fa), "not orthonormal");
  EXPECT_ERROR_NAMES(NormalwashArxRom(sample_info(), k, I.topRows(3), fa), "basis rows (one per panel)");
  EXPECT_ERROR_NAMES(NormalwashArxRom(sample_info(), k, I.leftCols(3), fa), "inputs of the feature ARX");
  SampleInfo pi = sample_info();
  pi.time_base = TimeBase::Physical;
  EXPECT_ERROR_NAMES(NormalwashArxRom(pi, k, I, fa), "reduced time base");
  SampleInfo d0 = sample_info();
  d0.input_derivatives = 0;
  EXPECT_ERROR_NAMES(NormalwashArxRom(d0, k, I, fa), "input_derivatives 1");
  SampleInfo d2 = sample_info();
  d2.input_derivatives = 2;
  EXPECT_ERROR_NAMES(NormalwashArxRom(d2, k, I, fa), "input_derivatives 1");
  SampleInfo labels = sample_info();
  labels.mode_labels = {"a", "b", "c"};
  EXPECT_ERROR_NAMES(NormalwashArxRom(labels, k, I, fa), "mode labels");
  EXPECT_ERROR_NAMES(NormalwashArxRom(sample_info(), k3, Eigen::MatrixXd::Identity(4, 4), fa), "mode labels");
  // features() of an input of the wrong size.
  EXPECT_ERROR_NAMES(ref.features(Eigen::VectorXd::Zero(3)), "input [q; q']");
}
