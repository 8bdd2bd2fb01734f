#include "escape/manifolds/kick_problem.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "escape/core/format.hpp"
#include "escape/core/root_finding.hpp"
#include "escape/manifolds/format_vector.hpp"

namespace escape {
namespace {

// A vector of n finite entries, or std::invalid_argument naming what it is.
void check_vector(const char* where, const char* what, const Eigen::VectorXd& v, int n) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string(where) + ": " + what + " has " +
                                format_number(static_cast<long>(v.size())) + " entries, expected " +
                                format_number(n) + " (one per degree of freedom)");
  }
  if (!v.allFinite()) {
    throw std::invalid_argument(std::string(where) + ": " + what + " " + format_vector(v) +
                                " is not finite");
  }
}

const DynamicalSystem& checked(const std::shared_ptr<const DynamicalSystem>& system) {
  if (!system) throw std::invalid_argument("KickProblem: no system");
  return *system;
}

const KickOptions& checked(const KickOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("KickProblem: " + error);
  return options;
}

// (q0, p(0)): the configuration at rest. A model that throws there (a configuration outside its
// domain) is reported with q0.
Eigen::VectorXd rest_state_of(const DynamicalSystem& system, const Eigen::VectorXd& q0,
                              const MomentumOptions& options) {
  const int n = system.degrees_of_freedom();
  check_vector("KickProblem", "the configuration", q0, n);
  MomentumSummary m;
  try {
    m = momentum_from_velocity(system, q0, Eigen::VectorXd::Zero(n), options);
    (void)system.hamiltonian(m.state);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument("KickProblem: the configuration q0 = " + format_vector(q0) +
                                " is outside the model's domain: " + e.what());
  }
  if (!m.converged()) {
    throw std::invalid_argument("KickProblem: no momentum at rest at q0 = " + format_vector(q0) +
                                ": " + to_string(m.stop) + " (residual " +
                                format_number(m.residual) + ")");
  }
  return m.state;
}

EscapeClassifierOptions resolved(const KickOptions& options, const DynamicalSystem& system,
                                 const Saddle& saddle, const Eigen::VectorXd& q0, double rest_xi) {
  if (saddle.degrees_of_freedom() != system.degrees_of_freedom()) {
    throw std::invalid_argument(
        "KickProblem: the saddle has " + format_number(saddle.degrees_of_freedom()) +
        " degrees of freedom, the system " + format_number(system.degrees_of_freedom()));
  }
  if (!saddle.normal_form.damped.saddle) {
    throw std::invalid_argument("KickProblem: the damped linearization is not a saddle: " +
                                saddle.normal_form.damped.description);
  }
  if (system.is_conservative() && options.escape.criterion == EscapeCriterion::kBeforeCapture) {
    throw std::invalid_argument(
        "KickProblem: the system is conservative, so no orbit above the saddle's energy is ever "
        "captured by its energy and the criterion 'before capture' cannot decide; use "
        "EscapeCriterion::kFirstPassage (escape on the first visit to the neck)");
  }
  const double distance = (q0 - saddle.state().head(system.degrees_of_freedom())).norm();
  const bool on_surface = std::abs(rest_xi) <= 1e-10 * distance;
  EscapeClassifierOptions escape = options.escape;
  if (options.target_side != 0) {
    escape.target_side = options.target_side;
  } else if (on_surface) {
    throw std::invalid_argument(
        "KickProblem: the configuration q0 = " + format_vector(q0) +
        " lies on the saddle's dividing surface (xi = " + format_number(rest_xi) +
        " at rest): it has no side; give the side to escape to (target_side +1 or -1) and the "
        "half width of the far section");
  } else {
    escape.target_side = rest_xi < 0.0 ? 1 : -1;
  }
  if (options.half_width > 0.0) {
    escape.half_width = options.half_width;
  } else if (on_surface) {
    throw std::invalid_argument(
        "KickProblem: the configuration q0 = " + format_vector(q0) +
        " lies on the saddle's dividing surface (xi = " + format_number(rest_xi) +
        " at rest): give the half width of the far section");
  } else {
    escape.half_width = std::abs(rest_xi);
  }
  if (escape.criterion == EscapeCriterion::kFirstPassage && escape.near_half_width == 0.0) {
    // Behind the start by the far section's width: a kick away from the saddle is a return.
    escape.near_half_width = std::abs(rest_xi) + escape.half_width;
  }
  return escape;
}

}  // namespace

bool KickOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (target_side < -1 || target_side > 1) {
    return fail("target_side must be -1, 0 (automatic) or +1, got " + format_number(target_side));
  }
  if (!(half_width >= 0.0) || !std::isfinite(half_width)) {
    return fail("half_width must be >= 0 (0: automatic), got " + format_number(half_width));
  }
  if (escape.undecided_retries > kMaxUndecidedRetries) {
    return fail("escape.undecided_retries must be at most " + format_number(kMaxUndecidedRetries) +
                " (each integrates 4x longer than the last), got " +
                format_number(escape.undecided_retries));
  }
  if (momentum.max_iterations > kMaxMomentumIterations) {
    return fail("momentum.max_iterations must be at most " + format_number(kMaxMomentumIterations) +
                ", got " + format_number(momentum.max_iterations));
  }
  EscapeClassifierOptions escape_checked = escape;
  escape_checked.target_side = 1;
  escape_checked.half_width = 1.0;
  return escape_checked.IsValid(error) && momentum.IsValid(error);
}

KickProblem::KickProblem(std::shared_ptr<const DynamicalSystem> system, const Saddle& saddle,
                         const Eigen::VectorXd& configuration, const KickOptions& options)
    : system_(std::move(system)),
      saddle_(saddle),
      configuration_(configuration),
      options_(checked(options)),
      rest_state_(rest_state_of(checked(system_), configuration, options.momentum)),
      rest_energy_(system_->hamiltonian(rest_state_) - system_->hamiltonian(saddle.state())),
      rest_xi_(NeckCoordinate(saddle)(rest_state_)),
      classifier_(*system_, saddle_, resolved(options, *system_, saddle, configuration, rest_xi_)) {
}

Eigen::VectorXd KickProblem::state(const Eigen::VectorXd& velocity) const {
  const int n = degrees_of_freedom();
  check_vector("KickProblem::state", "the velocity", velocity, n);
  const MomentumSummary m = momentum_from_velocity(*system_, configuration_, velocity,
                                                   options_.momentum, rest_state_.tail(n));
  if (!m.converged()) {
    throw std::runtime_error("KickProblem: no momentum for the velocity " +
                             format_vector(velocity) + " at q0 = " + format_vector(configuration_) +
                             ": " + to_string(m.stop) + " (residual " + format_number(m.residual) +
                             ")");
  }
  return m.state;
}

double KickProblem::energy(const Eigen::VectorXd& velocity) const {
  return classifier_.energy(state(velocity));
}

EscapeResult KickProblem::classify(const Eigen::VectorXd& velocity) const {
  const Eigen::VectorXd z = state(velocity);
  const double xi = classifier_.neck_coordinate(z);
  if (target_side() * xi >= half_width()) {
    // Where xi depends on the momentum (gyroscopic terms), a kick can move it past the far
    // section although q0 stays put.
    throw std::invalid_argument(
        "KickProblem: the kick " + format_vector(velocity) +
        " at q0 = " + format_vector(configuration_) + " starts beyond the far section (xi = " +
        format_number(xi) + ", far section at xi = " + format_number(target_side() * half_width()) +
        "; xi depends on the momentum here): give a larger half width of the far section");
  }
  return classifier_.classify(z);
}

double KickProblem::energetic_bound(const Eigen::VectorXd& direction) const {
  const int n = degrees_of_freedom();
  check_vector("KickProblem::energetic_bound", "the direction", direction, n);
  if (!(direction.norm() > 0.0)) {
    throw std::invalid_argument("KickProblem::energetic_bound: the direction " +
                                format_vector(direction) + " is zero");
  }
  if (rest_energy_ >= 0.0) return 0.0;
  const Eigen::VectorXd d = direction.normalized();
  const auto energy_at = [&](double v) { return energy(v * d); };
  // The quadratic model E(v) ~ E(0) + v^2 d . (d2H/dp2)^-1 d / 2 is exact for mechanical H.
  const Eigen::MatrixXd mass = system_->hamiltonian_hessian(rest_state_).bottomRightCorner(n, n);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(mass);
  const double metric = ldlt.info() == Eigen::Success ? d.dot(ldlt.solve(d)) : 0.0;
  double upper = metric > 0.0 ? std::sqrt(-2.0 * rest_energy_ / metric) : speed_scale();
  double e_upper = energy_at(upper);
  for (int k = 0; k < 60 && e_upper < 0.0; ++k) {
    upper *= 2.0;
    e_upper = energy_at(upper);
  }
  if (!(e_upper >= 0.0)) {
    throw std::runtime_error(
        "KickProblem::energetic_bound: H - H(z*) stays below 0 up to the speed " +
        format_number(upper) + " along " + format_vector(d));
  }
  if (e_upper == 0.0) return upper;
  const RootSummary root = find_root(energy_at, 0.0, upper, rest_energy_, e_upper);
  if (!root.converged()) {
    throw std::runtime_error("KickProblem::energetic_bound: " + to_string(root.stop) + " along " +
                             format_vector(d));
  }
  return root.bracket.lower;
}

}  // namespace escape
