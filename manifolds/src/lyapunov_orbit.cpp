#include "escape/manifolds/lyapunov_orbit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "escape/continuation/periodic_orbit_family.hpp"
#include "escape/core/format.hpp"

namespace escape {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string format(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// The collocation that finds the start of the differential correction (and the answer when
// the correction does not improve it): the orbit's tolerances, the continuation from a small
// orbit, the check of the collocation orbit on the flow and its monodromy's integration.
struct CollocationStart {
  LyapunovOrbitOptions orbit;
  PeriodicFamilyOptions continuation = PeriodicFamilyOptions::from_a_saddle_centre();
  FlowOptions periodicity_flow = dop853(LyapunovOrbitOptions::default_flow());
  double periodicity_tolerance = 1e-6;
  FlowOptions monodromy_flow = dop853(LyapunovOrbitOptions::default_flow());

  static FlowOptions dop853(FlowOptions f) {
    f.method = FlowMethod::kDop853;
    return f;
  }
};

// Normal-form indices of the unknowns y = (q1, p1, p2) and of the section coordinate q2.
constexpr std::array<int, 3> kUnknowns = {0, 2, 3};
constexpr int kSectionIndex = 1;

// Below this fraction of max(1, |H(z*)|) the energy above the saddle is integrated instead of
// differenced (the difference would keep less than 11 digits of it, energy_tolerance 1e-9).
constexpr double kDirectEnergyFraction = 1e-4;

// One return to Sigma = {q2 = 0} from the start point with section coordinates y: the
// residual F(y; h), its Jacobian dF/dy and what the orbit needs afterwards.
struct ReturnMap {
  bool ok = false;
  std::string failure;
  double period = 0.0;
  State z0 = State::Zero();
  State z_return = State::Zero();
  Matrix4 monodromy = Matrix4::Identity();
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Zero();
};

class ReturnProblem {
 public:
  ReturnProblem(const TwoDofSystem& system, const TwoDofSaddle& saddle,
                const LyapunovOrbitOptions& options)
      : system_(system),
        saddle_(saddle),
        options_(options),
        section_normal_(saddle.normal_form.C_inverse.row(kSectionIndex).transpose()),
        saddle_energy_(system.hamiltonian(saddle.state())),
        linear_period_(2.0 * std::numbers::pi / saddle.normal_form.omega_p),
        time_limit_(options.max_period_factor * linear_period_) {}

  double saddle_energy() const { return saddle_energy_; }
  // The period the returns should have (0: the second crossing of Sigma is the return).
  void expect_period(double period) { expected_period_ = period; }

  // h(z) = H(z) - H(z*), without the cancellation of the difference for small h.
  double energy_above(const State& z) const {
    const double direct = system_.hamiltonian(z) - saddle_energy_;
    if (std::abs(direct) > kDirectEnergyFraction * std::max(1.0, std::abs(saddle_energy_))) {
      return direct;
    }
    // h = integral over t in [0, 1] of grad H(z* + t dz) . dz (8-point Gauss-Legendre: the
    // segment is short against the distance to any singularity of H here).
    static constexpr std::array<double, 4> kNodes = {0.1834346424956498, 0.5255324099163290,
                                                     0.7966664774136267, 0.9602898564975363};
    static constexpr std::array<double, 4> kWeights = {0.3626837833783620, 0.3137066458778873,
                                                       0.2223810344533745, 0.1012285362903763};
    const State& z_star = saddle_.state();
    const State dz = z - z_star;
    double sum = 0.0;
    for (std::size_t k = 0; k < kNodes.size(); ++k) {
      for (const double t : {0.5 * (1.0 - kNodes[k]), 0.5 * (1.0 + kNodes[k])}) {
        sum += kWeights[k] * system_.hamiltonian_gradient(z_star + t * dz).dot(dz);
      }
    }
    return 0.5 * sum;
  }

  // Return-map evaluations so far (each one integration of the variational equations over
  // a revolution).
  long evaluations() const { return evaluations_; }

  ReturnMap evaluate(const Eigen::Vector3d& y, double energy) const {
    ++evaluations_;
    ReturnMap r;
    r.z0 = lyapunov_section_state(saddle_, y);
    const State& z_star = saddle_.state();
    const State n = section_normal_;
    auto g = [n, z_star](double, const State& z) { return n.dot(z - z_star); };
    // Start on Sigma with q2 decreasing: the half-way crossing (q2 increasing) first, then
    // the full return (q2 decreasing). Two stages, so that a start a round-off away from
    // Sigma can never count as the return.
    const TwoDofFlowEvent half{"q2 = 0 increasing", g, EventDirection::kIncreasing, true};
    const TwoDofFlowEvent full{"q2 = 0 decreasing", g, EventDirection::kDecreasing, true};
    // With an expected period (a large orbit may cross Sigma more than twice per revolution),
    // the first stage runs to 0.9 of it and the return is the next crossing.
    const TwoDofVariationalResult first =
        expected_period_ > 0.0 ? integrate_variational(system_, r.z0, Matrix4::Identity(), 0.0,
                                                       0.98 * expected_period_, {}, options_.flow)
                               : integrate_variational(system_, r.z0, Matrix4::Identity(), 0.0,
                                                       time_limit_, {half}, options_.flow);
    if (first.flow.stop !=
        (expected_period_ > 0.0 ? FlowStop::kReachedEnd : FlowStop::kTerminalEvent)) {
      r.failure = "no half-way crossing of q2 = 0 within t = " + format(time_limit_) + " (" +
                  first.flow.message + ")";
      return r;
    }
    // With an expected period the start may cross Sigma either way (far along a family the
    // crossing at tau = 0 of the collocation orbit need not stay decreasing).
    const TwoDofFlowEvent any{"q2 = 0", g, EventDirection::kAny, true};
    const TwoDofVariationalResult second =
        integrate_variational(system_, first.flow.z_final, first.tangents_final, first.flow.t_final,
                              std::max(time_limit_, 1.5 * expected_period_),
                              {expected_period_ > 0.0 ? any : full}, options_.flow);
    if (second.flow.stop != FlowStop::kTerminalEvent) {
      r.failure = "no return to q2 = 0 within t = " + format(time_limit_) + " (" +
                  second.flow.message + ")";
      return r;
    }
    r.period = second.flow.t_final;
    // A return after a small fraction of the linear period is a wiggle across Sigma, not a
    // revolution (and z(T) ~ z0 there would attract Newton to a spurious solution).
    if (first.flow.t_final < 0.1 * linear_period_ || r.period < 0.25 * linear_period_) {
      r.failure = "return to q2 = 0 after t = " + format(r.period) +
                  ", far below the linear period " + format(linear_period_);
      return r;
    }
    r.z_return = second.flow.z_final;
    r.monodromy = second.tangents_final;
    // The return map's derivative, with the return time eliminated.
    const State f = system_.vector_field(r.z_return);
    const double crossing_speed = n.dot(f);
    if (!(std::abs(crossing_speed) > 0.0)) {
      r.failure = "the orbit touches q2 = 0 tangentially at the return";
      return r;
    }
    const Matrix4 projector = Matrix4::Identity() - f * n.transpose() / crossing_speed;
    const Matrix4 d_normal =
        saddle_.normal_form.C_inverse * projector * r.monodromy * saddle_.normal_form.C;
    const State w0 = saddle_.normal_form.to_normal(r.z0 - z_star);
    const State w1 = saddle_.normal_form.to_normal(r.z_return - z_star);
    const State grad_h = system_.hamiltonian_gradient(r.z0);
    const Eigen::RowVector4d energy_row = grad_h.transpose() * saddle_.normal_form.C;
    r.residual << w1[0] - w0[0], w1[2] - w0[2], energy_above(r.z0) - energy;
    for (int j = 0; j < 3; ++j) {
      const int c = kUnknowns[static_cast<std::size_t>(j)];
      r.jacobian(0, j) = d_normal(0, c) - (c == 0 ? 1.0 : 0.0);
      r.jacobian(1, j) = d_normal(2, c) - (c == 2 ? 1.0 : 0.0);
      r.jacobian(2, j) = energy_row[c];
    }
    r.ok = r.residual.allFinite() && r.jacobian.allFinite();
    if (!r.ok) r.failure = "non-finite residual or jacobian";
    return r;
  }

 private:
  const TwoDofSystem& system_;
  const TwoDofSaddle& saddle_;
  const LyapunovOrbitOptions& options_;
  State section_normal_;
  double saddle_energy_;
  double linear_period_;
  double time_limit_;
  double expected_period_ = 0.0;
  mutable long evaluations_ = 0;
};

// Multipliers, their error and the stability index from the monodromy matrix at z (the
// field f there): lambda_u and lambda_s the eigenvalues of largest and smallest modulus, the
// trivial pair the multiplier of the flow direction and the one the middle eigenvalues'
// product leaves (the Jordan block's eigenvalues split by the square root of M's error).
void set_multipliers(const Matrix4& monodromy, const State& z, const State& f,
                     LyapunovOrbit* orbit) {
  Eigen::EigenSolver<Matrix4> eig(monodromy, false);
  std::array<std::complex<double>, 4> values;
  for (int i = 0; i < 4; ++i) values[static_cast<std::size_t>(i)] = eig.eigenvalues()[i];
  std::sort(values.begin(), values.end(),
            [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  const std::complex<double> lambda_u = values[0], lambda_s = values[3];
  const double along_flow = f.dot(monodromy * f) / f.squaredNorm();
  // The middle eigenvalues' product (their sum and product are well conditioned, unlike each
  // of them; and more accurate than an LU determinant of this non-normal matrix).
  const double other = (values[1] * values[2] / along_flow).real();
  orbit->multipliers = {lambda_u, std::max(along_flow, other), std::min(along_flow, other),
                        lambda_s};
  orbit->multiplier_state = z;
  orbit->stability_index = 0.5 * (lambda_u.real() + lambda_s.real());
  double error = std::max(
      {std::abs(lambda_u * lambda_s - 1.0), std::abs(along_flow - 1.0), std::abs(other - 1.0)});
  if (!std::isfinite(error)) error = INFINITY;
  orbit->summary.multiplier_error = error;
}

// After every other check passed: converged, or not for the multipliers.
void check_multipliers(const LyapunovOrbitOptions& options, LyapunovOrbit* orbit) {
  LyapunovSummary& s = orbit->summary;
  s.multiplier_tolerance = options.multiplier_tolerance;
  if (s.stop == LyapunovStop::kConverged && !(s.multiplier_error <= options.multiplier_tolerance)) {
    s.stop = LyapunovStop::kInaccurateMultipliers;
    s.message += std::string(s.message.empty() ? "" : "; ") + "multiplier error " +
                 format_number(s.multiplier_error) + " above " +
                 format_number(options.multiplier_tolerance);
  }
}

void fill_orbit(const TwoDofSystem& system, const ReturnProblem& problem, const ReturnMap& map,
                const Eigen::Vector3d& y, LyapunovOrbit* orbit) {
  orbit->initial_state = map.z0;
  orbit->section_coordinates = y;
  orbit->hamiltonian = system.hamiltonian(map.z0);
  orbit->energy = problem.energy_above(map.z0);
  orbit->period = map.period;
  orbit->periodicity_residual = (map.z_return - map.z0).cwiseAbs().maxCoeff();
  orbit->monodromy = map.monodromy;
  set_multipliers(map.monodromy, map.z0, system.vector_field(map.z0), orbit);
}

void check_input(const TwoDofSystem& system, const TwoDofSaddle& saddle, double energy,
                 const LyapunovOrbitOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("lyapunov_orbit: " + error);
  if (!(energy > 0.0) || !std::isfinite(energy)) {
    throw std::invalid_argument("lyapunov_orbit: energy h = " + format(energy) +
                                " must be positive and finite");
  }
  if (!system.is_conservative()) {
    throw std::invalid_argument(
        "lyapunov_orbit: the system is not conservative (a Lyapunov orbit needs c_d = 0 / no "
        "drag)");
  }
  if (!(saddle.normal_form.omega_p > 0.0) || !(saddle.normal_form.lambda > 0.0)) {
    throw std::invalid_argument("lyapunov_orbit: the saddle has no centre frequency omega_p = " +
                                format(saddle.normal_form.omega_p));
  }
}

}  // namespace

bool LyapunovOrbitOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(residual_tolerance > 0.0)) {
    return fail("residual_tolerance = " + format(residual_tolerance) + " must be positive");
  }
  if (!(energy_tolerance > 0.0) || !std::isfinite(energy_tolerance)) {
    return fail("energy_tolerance = " + format(energy_tolerance) + " must be positive");
  }
  if (!(step_tolerance >= 0.0)) {
    return fail("step_tolerance = " + format(step_tolerance) + " must be >= 0");
  }
  if (max_iterations < 1) {
    return fail("max_iterations = " + format_number(max_iterations) + " must be >= 1");
  }
  if (!(multiplier_tolerance > 0.0)) {
    return fail("multiplier_tolerance = " + format(multiplier_tolerance) + " must be positive");
  }
  if (!(max_period_factor > 1.0) || !std::isfinite(max_period_factor)) {
    return fail("max_period_factor = " + format(max_period_factor) + " must be > 1");
  }
  if (flow.method == FlowMethod::kBdf) {
    return fail("flow.method = bdf: the variational equations need another method");
  }
  return flow.IsValid(error);
}

std::string to_string(LyapunovStop stop) {
  switch (stop) {
    case LyapunovStop::kConverged:
      return "converged";
    case LyapunovStop::kMaxIterations:
      return "max iterations";
    case LyapunovStop::kNoReturn:
      return "no return to the section";
    case LyapunovStop::kSingularJacobian:
      return "singular jacobian";
    case LyapunovStop::kNotPeriodic:
      return "not periodic on the flow";
    case LyapunovStop::kInaccurateMultipliers:
      return "multipliers inaccurate";
  }
  return "unknown";
}

std::string LyapunovSummary::BriefReport() const {
  std::ostringstream out;
  out << "lyapunov orbit: " << to_string(stop) << ", " << iterations << " iterations, "
      << integrations << " integrations, residual " << residual << " (tolerance " << tolerance
      << "), energy error " << energy_error << " of h (tolerance " << energy_tolerance
      << "), multiplier error " << multiplier_error << " (tolerance " << multiplier_tolerance
      << "), " << wall_seconds << " s";
  if (!message.empty()) out << ": " << message;
  return out.str();
}

State lyapunov_section_state(const TwoDofSaddle& saddle, const Eigen::Vector3d& y) {
  State w = State::Zero();
  for (int j = 0; j < 3; ++j) w[kUnknowns[static_cast<std::size_t>(j)]] = y[j];
  return saddle.state() + saddle.normal_form.from_normal(w);
}

namespace {

// How far a return map is from convergence at energy h: max |F| over the rows (the
// summary's residual), and the merit max(max |F_periodicity| / residual_tolerance,
// |F_energy| / energy_scale) that Newton drives below 1, energy_scale = min(residual_tolerance,
// energy_tolerance h).
struct Distance {
  double residual = INFINITY;
  double merit = INFINITY;
  double energy_error = INFINITY;  // |F_energy| / h
};

Distance distance(const ReturnMap& map, double energy, const LyapunovOrbitOptions& options) {
  if (!map.ok) return {};
  const Eigen::Vector3d& f = map.residual;
  const double energy_scale =
      std::min(options.residual_tolerance, options.energy_tolerance * std::abs(energy));
  return {f.cwiseAbs().maxCoeff(),
          std::max(std::max(std::abs(f[0]), std::abs(f[1])) / options.residual_tolerance,
                   std::abs(f[2]) / energy_scale),
          std::abs(f[2]) / std::abs(energy)};
}

// Newton on F(y; h) = 0 from y (no fallback).
LyapunovOrbit correct_orbit(const TwoDofSystem& system, const TwoDofSaddle& saddle, double energy,
                            const LyapunovOrbitOptions& options, Eigen::Vector3d y,
                            double expected_period = 0.0) {
  const auto start = Clock::now();
  ReturnProblem problem(system, saddle, options);
  problem.expect_period(expected_period);

  LyapunovOrbit orbit;
  LyapunovSummary& s = orbit.summary;
  s.tolerance = options.residual_tolerance;
  s.energy_tolerance = options.energy_tolerance;
  ReturnMap map = problem.evaluate(y, energy);
  s.integrations = 1;
  Distance current = distance(map, energy, options);
  while (true) {
    if (!map.ok) {
      s.stop = LyapunovStop::kNoReturn;
      s.message = map.failure;
      break;
    }
    if (current.merit <= 1.0) {
      s.stop = LyapunovStop::kConverged;
      break;
    }
    if (s.iterations >= options.max_iterations) {
      s.stop = LyapunovStop::kMaxIterations;
      s.message = "residual " + format(current.residual) + ", energy error " +
                  format(current.energy_error) + " of h after " + format_number(s.iterations) +
                  " iterations";
      break;
    }
    Eigen::FullPivLU<Eigen::Matrix3d> lu(map.jacobian);
    if (!lu.isInvertible()) {
      s.stop = LyapunovStop::kSingularJacobian;
      s.message = "the Newton matrix is singular at residual " + format(current.residual);
      break;
    }
    const Eigen::Vector3d step = -lu.solve(map.residual);
    ++s.iterations;

    // Backtracking: halve the step while the merit grows (or the orbit is lost).
    double factor = 1.0;
    ReturnMap trial;
    Distance next;
    for (int halving = 0; halving < 6; ++halving, factor *= 0.5) {
      trial = problem.evaluate(y + factor * step, energy);
      ++s.integrations;
      next = distance(trial, energy, options);
      if (next.merit < current.merit || next.merit <= 1.0) break;
    }
    const bool small_step =
        factor * step.cwiseAbs().maxCoeff() <= options.step_tolerance * std::max(1.0, y.norm());
    if (!(next.merit < current.merit) && !small_step) {
      s.stop = LyapunovStop::kMaxIterations;
      s.message = "no decrease of the residual " + format(current.residual) + " (energy error " +
                  format(current.energy_error) + " of h) along the Newton step";
      break;
    }
    if (trial.ok) {
      y += factor * step;
      map = trial;
      current = next;
    }
    // A step at round-off: accept a periodicity residual up to 100 residual_tolerance, never
    // an energy outside energy_tolerance.
    if (small_step && current.residual <= 100.0 * options.residual_tolerance &&
        current.energy_error <= options.energy_tolerance) {
      s.stop = LyapunovStop::kConverged;
      s.message = "step below step_tolerance";
      break;
    }
  }
  s.residual = current.residual;
  s.energy_error = current.energy_error;
  if (map.ok) fill_orbit(system, problem, map, y, &orbit);
  check_multipliers(options, &orbit);
  s.wall_seconds = seconds_since(start);
  return orbit;
}

// The saddle's periodic-orbit problem in normal-form coordinates w = C^-1 (z - z*): the
// orbit's size is its amplitude (sqrt(2 h / omega_p) for small h) whatever the model's units,
// and the section q2 = 0 is a coordinate plane.
PeriodicOrbitProblem normal_form_problem(const TwoDofSystem& system, const TwoDofSaddle& saddle,
                                         const ReturnProblem& returns,
                                         const FlowOptions& monodromy_flow) {
  const Matrix4 c = saddle.normal_form.C;
  const Matrix4 c_inverse = saddle.normal_form.C_inverse;
  const State z_star = saddle.state();
  PeriodicOrbitProblem p;
  p.dimension = kStateDimension;
  p.field = [&system, c, c_inverse, z_star](const Eigen::VectorXd& w, Eigen::VectorXd* f,
                                            Eigen::MatrixXd* jacobian) {
    const State z = z_star + c * State(w);
    if (jacobian != nullptr) {
      const TwoDofFieldAndJacobian fj = system.vector_field_with_jacobian(z);
      *f = c_inverse * fj.f;
      *jacobian = c_inverse * fj.jacobian * c;
    } else {
      *f = c_inverse * system.vector_field(z);
    }
    return true;
  };
  p.integral = [&system, &returns, c, z_star](const Eigen::VectorXd& w, Eigen::VectorXd* gradient) {
    const State z = z_star + c * State(w);
    if (gradient != nullptr) *gradient = c.transpose() * system.hamiltonian_gradient(z);
    return returns.energy_above(z);
  };
  p.section_normal = Eigen::VectorXd::Unit(kStateDimension, kSectionIndex);
  p.transition = [&system, c, c_inverse, z_star, monodromy_flow](
                     const Eigen::VectorXd& w, double duration, Eigen::MatrixXd* transition,
                     std::string* failure) {
    const TwoDofVariationalResult r = integrate_variational(
        system, z_star + c * State(w), Matrix4::Identity(), 0.0, duration, {}, monodromy_flow);
    if (r.flow.stop != FlowStop::kReachedEnd) {
      *failure = r.flow.message;
      return false;
    }
    *transition = c_inverse * Matrix4(r.tangents_final) * c;
    return true;
  };
  return p;
}

// The linear orbit of energy h on tau in [0, 1], starting on Sigma with q2 decreasing.
std::function<Eigen::VectorXd(double)> linear_orbit(const TwoDofSaddle& saddle, double energy) {
  const double r = std::sqrt(2.0 * energy / saddle.normal_form.omega_p);
  return [r](double tau) {
    const double phase = 2.0 * std::numbers::pi * tau;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(kStateDimension);
    w[1] = -r * std::sin(phase);
    w[3] = -r * std::cos(phase);
    return w;
  };
}

// The orbit of energy h by collocation: from the linear orbit at h or, when that fails, at
// h / 4, h / 16, ... and continued from there to h.
struct CollocatedOrbit {
  std::optional<PeriodicOrbitSolution> orbit;
  std::optional<PeriodicOrbitSolution> start;  // the first orbit that converged
  int iterations = 0;
  int steps = 0;
  std::string message;
};

CollocatedOrbit collocated_orbit(const PeriodicOrbitProblem& problem, const TwoDofSaddle& saddle,
                                 double energy, const PeriodicFamilyOptions& family) {
  CollocatedOrbit r;
  const double linear_period = 2.0 * std::numbers::pi / saddle.normal_form.omega_p;
  double h0 = energy;
  for (int quarter = 0; quarter < 40; ++quarter, h0 *= 0.25) {
    PeriodicOrbitCorrection c = correct_periodic_orbit(problem, linear_orbit(saddle, h0),
                                                       linear_period, h0, family.collocation);
    r.iterations += c.orbit.newton_iterations;
    // Far from the linear orbit collocation may converge to another periodic orbit: the start
    // must stay close to the linear one (period within 5 %, amplitude within 20 %).
    const double amplitude = c.orbit.values.cwiseAbs().maxCoeff();
    const double r_linear = std::sqrt(2.0 * h0 / saddle.normal_form.omega_p);
    if (c.converged() && std::abs(c.orbit.period - linear_period) <= 0.05 * linear_period &&
        std::abs(amplitude - r_linear) <= 0.2 * r_linear) {
      r.start = c.orbit;
      break;
    }
    if (c.converged())
      c.message = "converged far from the linear orbit (period " + format(c.orbit.period) + ")";
    r.message =
        "from the linear orbit at h = " + format(h0) + ": " + to_string(c.stop) + ", " + c.message;
  }
  if (!r.start) {
    r.message =
        "no energy down to h / 4^40 converged from the linear orbit (last " + r.message + ")";
    return r;
  }
  r.message.clear();
  if (h0 == energy) {
    r.orbit = r.start;
    return r;
  }
  PeriodicFamilyOptions options = family;
  options.target = energy;
  options.report_parameters.clear();
  const PeriodicFamily f = continue_periodic_family(problem, *r.start, options);
  r.iterations += f.summary.newton_iterations;
  r.steps = f.summary.steps;
  if (f.summary.stop == PeriodicFamilyStop::kTargetReached) {
    r.orbit = f.orbits.back();
    r.message = "continued by collocation from h = " + format(h0) + " (" +
                format_number(f.summary.steps) + " steps)";
  } else {
    r.message = "continuation from h = " + format(h0) + " stopped: " + f.summary.BriefReport();
  }
  return r;
}

// A LyapunovOrbit from a collocation solution: the initial state, period and multipliers of
// the collocation, the periodicity residual from integrating the initial state over T.
LyapunovOrbit collocation_orbit(const TwoDofSystem& system, const TwoDofSaddle& saddle,
                                const ReturnProblem& returns, const PeriodicOrbitProblem& problem,
                                const PeriodicOrbitSolution& solution,
                                const CollocationStart& options) {
  const auto start = Clock::now();
  LyapunovOrbit orbit;
  const State w0 = State(solution.initial_state());
  orbit.initial_state = saddle.state() + saddle.normal_form.from_normal(w0);
  orbit.section_coordinates = Eigen::Vector3d(w0[0], w0[2], w0[3]);
  orbit.hamiltonian = system.hamiltonian(orbit.initial_state);
  orbit.energy = returns.energy_above(orbit.initial_state);
  orbit.period = solution.period;
  const Matrix4& c = saddle.normal_form.C;
  const Matrix4& c_inverse = saddle.normal_form.C_inverse;
  const OrbitMonodromy base = orbit_monodromy(problem, solution);
  const State z_base = saddle.state() + c * State(base.state);
  const Matrix4 monodromy_base = c * Matrix4(base.matrix) * c_inverse;
  set_multipliers(monodromy_base, z_base, system.vector_field(z_base), &orbit);
  // The monodromy at z0 itself (the stable tube's eigenvector is taken there).
  orbit.monodromy = monodromy_base;
  std::string monodromy_note = base.message;
  if (base.mesh_point != 0 || !base.from_flow) {
    const TwoDofVariationalResult at_start =
        integrate_variational(system, orbit.initial_state, Matrix4::Identity(), 0.0, orbit.period,
                              {}, options.monodromy_flow);
    if (at_start.flow.stop == FlowStop::kReachedEnd) {
      orbit.monodromy = at_start.tangents_final;
    } else {
      orbit.monodromy = c * Matrix4(collocation_monodromy(problem, solution)) * c_inverse;
      monodromy_note += std::string(monodromy_note.empty() ? "" : "; ") +
                        "the monodromy at z0 is the collocation's (" + at_start.flow.message + ")";
    }
  }
  LyapunovSummary& s = orbit.summary;
  s.iterations = solution.newton_iterations;
  s.residual = solution.residual;
  s.tolerance = options.continuation.collocation.residual_tolerance;
  s.energy_tolerance = options.orbit.energy_tolerance;
  s.energy_error = std::abs(orbit.energy - solution.parameter) / std::abs(solution.parameter);
  const TwoDofFlowResult flow =
      integrate(system, orbit.initial_state, 0.0, orbit.period, {}, options.periodicity_flow);
  s.integrations = 1;
  if (!flow.ok()) {
    s.stop = LyapunovStop::kNoReturn;
    s.message = "the check integration over the period failed: " + flow.message;
    orbit.periodicity_residual = INFINITY;
  } else {
    orbit.periodicity_residual = (flow.z_final - orbit.initial_state).cwiseAbs().maxCoeff();
    const double size = std::max(orbit.initial_state.cwiseAbs().maxCoeff(),
                                 (orbit.initial_state - saddle.state()).cwiseAbs().maxCoeff());
    s.message = "collocation orbit (mesh " + format_number(solution.intervals()) + " x " +
                format_number(solution.degree) + ")";
    if (!monodromy_note.empty()) s.message += "; " + monodromy_note;
    if (s.energy_error > s.energy_tolerance) {
      s.stop = LyapunovStop::kMaxIterations;
    } else if (!(orbit.periodicity_residual <= options.periodicity_tolerance * size)) {
      s.stop = LyapunovStop::kNotPeriodic;
      s.message += ": periodicity residual " + format_number(orbit.periodicity_residual) +
                   " above " + format_number(options.periodicity_tolerance) + " x " +
                   format_number(size);
    } else {
      s.stop = LyapunovStop::kConverged;
    }
  }
  check_multipliers(options.orbit, &orbit);
  s.wall_seconds = seconds_since(start);
  return orbit;
}

}  // namespace

LyapunovOrbit lyapunov_orbit(const TwoDofSystem& system, const TwoDofSaddle& saddle, double energy,
                             const LyapunovOrbitOptions& options,
                             const std::optional<Eigen::Vector3d>& guess) {
  check_input(system, saddle, energy, options);
  if (guess) {
    if (!guess->allFinite()) throw std::invalid_argument("lyapunov_orbit: the guess is not finite");
    return correct_orbit(system, saddle, energy, options, *guess);
  }
  const auto start = Clock::now();
  const ReturnProblem returns(system, saddle, options);
  const CollocationStart defaults;
  const PeriodicOrbitProblem problem =
      normal_form_problem(system, saddle, returns, defaults.monodromy_flow);
  const CollocatedOrbit c = collocated_orbit(problem, saddle, energy, defaults.continuation);
  if (!c.orbit) {
    LyapunovOrbit failed;
    failed.summary.stop = LyapunovStop::kMaxIterations;
    failed.summary.message = "collocation: " + c.message;
    failed.summary.iterations = c.iterations;
    failed.summary.tolerance = options.residual_tolerance;
    failed.summary.energy_tolerance = options.energy_tolerance;
    failed.summary.multiplier_tolerance = options.multiplier_tolerance;
    failed.summary.wall_seconds = seconds_since(start);
    return failed;
  }
  const State w0 = State(c.orbit->initial_state());
  LyapunovOrbit orbit = correct_orbit(system, saddle, energy, options,
                                      Eigen::Vector3d(w0[0], w0[2], w0[3]), c.orbit->period);
  std::string how = "collocation";
  if (!c.message.empty()) how += " " + c.message;
  // The differential correction finishes the orbit where single shooting converges from the
  // collocation orbit to the same orbit; otherwise (strongly unstable large orbits) the
  // collocation orbit is the answer.
  const bool same = std::abs(orbit.period - c.orbit->period) <= 1e-6 * c.orbit->period;
  if (!orbit.summary.converged() || !same) {
    CollocationStart family;
    family.orbit = options;
    const std::string shooting = orbit.summary.BriefReport();
    orbit = collocation_orbit(system, saddle, returns, problem, *c.orbit, family);
    orbit.summary.message =
        how + "; the differential correction did not improve it (" + shooting + ")";
  } else {
    orbit.summary.message = how + ", finished by differential correction" +
                            (orbit.summary.message.empty() ? "" : "; " + orbit.summary.message);
  }
  orbit.summary.iterations += c.iterations;
  orbit.summary.wall_seconds = seconds_since(start);
  return orbit;
}

}  // namespace escape
