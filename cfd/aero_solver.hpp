#pragma once
// Flow models (strip theory, UVLM, 2D Euler, a user's external solver) behind one interface.
// An AeroSolver is an AeroModel (core/aero_model.hpp: reset / advance / accept, returning
// GAFs normalised by dynamic pressure) that also knows its reference length, so records
// can be written in reduced time s = U t / b.
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "core/aero_model.hpp"
#include "core/status.hpp"
#include "core/surface_kinematics.hpp"

namespace aerorom::cfd {

class AeroSolver : public core::AeroModel {
 public:
  // Reference semichord b [m]: reduced time s = U t / b, reduced frequency k = ω b / U.
  virtual double reference_semichord() const = 0;

  // Frequency-domain GAF matrix Q(ik) (n_modes x n_modes, per unit q∞) at reduced frequency
  // k, where the model has it analytically (strip theory); nullopt otherwise (use harmonic
  // runs instead).
  virtual std::optional<Eigen::MatrixXcd> gaf_matrix(double k, const core::FlightCondition& fc) const {
    return std::nullopt;
  }

  // Continuous-time linear realisation (e.g. strip theory with Wagner/Jones lag states), for
  // eigenvalue flutter analysis of the direct model; nullopt where the model has none.
  virtual std::optional<core::ReducedAeroStateSpace> continuous_realization() const { return std::nullopt; }

  // Names of the modal coordinates, n_modes() of them (e.g. "h", "alpha", "mode3"), for
  // records and plots. Default: "q1" ... "qn".
  virtual std::vector<std::string> mode_labels() const;

  // 2-D section models (typical section, Euler): semichord b [m] and elastic axis a
  // [semichords aft of mid-chord] their plunge and pitch coordinates refer to, so a coupling
  // with a typical-section structure can check that both files describe the same section;
  // nullopt for other models.
  virtual std::optional<double> section_elastic_axis() const { return std::nullopt; }

  // Coupling hints of flow solvers that pay per step and converge their loads iteratively (the
  // Euler kernel): the relative tolerance the strong-coupling sub-iterations can reach on its
  // loads (nullopt: the coupling's default), and the default time step in semichords of travel
  // b/U (nullopt: the coupling's rule from the structural periods).
  virtual std::optional<double> coupling_tolerance() const { return std::nullopt; }
  virtual std::optional<double> default_reduced_step() const { return std::nullopt; }

  // Work done once on a prototype before a sweep clones it (the Euler kernel converges its
  // steady start here, which every clone then reuses). A summary that is not ok is for the
  // caller to report; the solver stays usable.
  virtual core::Summary prepare() { return {}; }

  // Lifting-surface models whose loads are a fixed linear system driven by the panels'
  // normalwash (the fixed-surface UVLM): that input map, for the normalwash ARX
  // (aero_sysid/normalwash_arx.hpp); nullopt for other models.
  virtual std::optional<core::SurfaceKinematics> surface_kinematics() const { return std::nullopt; }
};

}  // namespace aerorom::cfd
