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
#include "state_space.hpp"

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

using detail::StateSpace;

// The saddle in the kernel's types, and the indices of mode k's problem in the normal-form
// coordinates w = (q1, .., qN, p1, .., pN).
template <class S>
struct OrbitFrame {
  using Vector = typename S::Vector;
  using Matrix = typename S::Matrix;
  using Y = Eigen::Matrix<double, S::kSectionDimension, 1>;
  using YMatrix = Eigen::Matrix<double, S::kSectionDimension, S::kSectionDimension>;

  OrbitFrame(const Saddle& saddle, int centre_mode)
      : z_star(saddle.state()),
        C(saddle.normal_form.C),
        C_inverse(saddle.normal_form.C_inverse),
        dimension(static_cast<int>(saddle.state().size())),
        dof(dimension / 2),
        mode(centre_mode),
        omega(saddle.normal_form.omegas[static_cast<std::size_t>(centre_mode - 1)]),
        lambda(saddle.normal_form.lambda) {
    for (int i = 0; i < dimension; ++i) {
      if (i == mode) continue;
      unknowns.push_back(i);
      if (i != dof + mode) periodic.push_back(i);
    }
  }

  // The state of section coordinates y: z* + C w, w = y with q_k = 0.
  Vector section_state(const Y& y) const {
    Vector w = Vector::Zero(dimension);
    for (int j = 0; j < dimension - 1; ++j) w[unknowns[static_cast<std::size_t>(j)]] = y[j];
    return z_star + C * w;
  }
  // y of the normal-form coordinates w.
  Y section_coordinates(const Vector& w) const {
    Y y(dimension - 1);
    for (int j = 0; j < dimension - 1; ++j) y[j] = w[unknowns[static_cast<std::size_t>(j)]];
    return y;
  }
  double linear_period() const { return 2.0 * std::numbers::pi / omega; }

  Vector z_star;
  Matrix C;
  Matrix C_inverse;
  int dimension;  // 2N
  int dof;        // N
  int mode;       // k: the section coordinate is q_k, index k
  double omega;   // omega_k
  double lambda;
  std::vector<int> unknowns;  // the indices of y: every one but q_k
  std::vector<int> periodic;  // the periodicity rows: every unknown but p_k
};

// Below this fraction of max(1, |H(z*)|) the energy above the saddle is integrated instead of
// differenced (the difference would keep less than 11 digits of it, energy_tolerance 1e-9).
constexpr double kDirectEnergyFraction = 1e-4;

// One return to Sigma = {q_k = 0} from the start point with section coordinates y: the
// residual F(y; h), its Jacobian dF/dy and what the orbit needs afterwards.
template <class S>
struct ReturnMap {
  using Y = typename OrbitFrame<S>::Y;
  bool ok = false;
  std::string failure;
  double period = 0.0;
  typename S::Vector z0;
  typename S::Vector z_return;
  typename S::Matrix monodromy;
  Y residual;
  typename OrbitFrame<S>::YMatrix jacobian;
};

template <class S>
class ReturnProblem {
 public:
  using Vector = typename S::Vector;
  using Matrix = typename S::Matrix;
  using Y = typename OrbitFrame<S>::Y;

  ReturnProblem(const typename S::System& system, const OrbitFrame<S>& frame,
                const LyapunovOrbitOptions& options)
      : system_(system),
        frame_(frame),
        options_(options),
        section_normal_(frame.C_inverse.row(frame.mode).transpose()),
        saddle_energy_(system.hamiltonian(frame.z_star)),
        linear_period_(frame.linear_period()),
        time_limit_(options.max_period_factor * linear_period_) {}

  double saddle_energy() const { return saddle_energy_; }
  // The period the returns should have (0: the second crossing of Sigma is the return).
  void expect_period(double period) { expected_period_ = period; }

  // h(z) = H(z) - H(z*), without the cancellation of the difference for small h.
  double energy_above(const Vector& z) const {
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
    const Vector& z_star = frame_.z_star;
    const Vector dz = z - z_star;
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

  ReturnMap<S> evaluate(const Y& y, double energy) const {
    ++evaluations_;
    ReturnMap<S> r;
    const int n = frame_.dimension;
    r.z0 = frame_.section_state(y);
    const Vector& z_star = frame_.z_star;
    const Vector normal = section_normal_;
    auto g = [normal, z_star](double, const Vector& z) { return normal.dot(z - z_star); };
    const std::string q = "q" + format_number(frame_.mode + 1) + " = 0";
    // Start on Sigma with q_k decreasing: the half-way crossing (q_k increasing) first, then
    // the full return (q_k decreasing). Two stages, so that a start a round-off away from
    // Sigma can never count as the return.
    const typename S::Event half{q + " increasing", g, EventDirection::kIncreasing, true};
    const typename S::Event full{q + " decreasing", g, EventDirection::kDecreasing, true};
    // With an expected period (a large orbit may cross Sigma more than twice per revolution),
    // the first stage runs to 0.98 of it and the return is the next crossing.
    const Matrix identity = Matrix::Identity(n, n);
    const typename S::Variational first =
        expected_period_ > 0.0 ? integrate_variational(system_, r.z0, identity, 0.0,
                                                       0.98 * expected_period_, {}, options_.flow)
                               : integrate_variational(system_, r.z0, identity, 0.0, time_limit_,
                                                       {half}, options_.flow);
    if (first.flow.stop !=
        (expected_period_ > 0.0 ? FlowStop::kReachedEnd : FlowStop::kTerminalEvent)) {
      r.failure = "no half-way crossing of " + q + " within t = " + format(time_limit_) + " (" +
                  first.flow.message + ")";
      return r;
    }
    // With an expected period the start may cross Sigma either way (far along a family the
    // crossing at tau = 0 of the collocation orbit need not stay decreasing).
    const typename S::Event any{q, g, EventDirection::kAny, true};
    const typename S::Variational second =
        integrate_variational(system_, first.flow.z_final, first.tangents_final, first.flow.t_final,
                              std::max(time_limit_, 1.5 * expected_period_),
                              {expected_period_ > 0.0 ? any : full}, options_.flow);
    if (second.flow.stop != FlowStop::kTerminalEvent) {
      r.failure = "no return to " + q + " within t = " + format(time_limit_) + " (" +
                  second.flow.message + ")";
      return r;
    }
    r.period = second.flow.t_final;
    // A return after a small fraction of the linear period is a wiggle across Sigma, not a
    // revolution (and z(T) ~ z0 there would attract Newton to a spurious solution).
    if (first.flow.t_final < 0.1 * linear_period_ || r.period < 0.25 * linear_period_) {
      r.failure = "return to " + q + " after t = " + format(r.period) +
                  ", far below the linear period " + format(linear_period_);
      return r;
    }
    r.z_return = second.flow.z_final;
    r.monodromy = second.tangents_final;
    // The return map's derivative, with the return time eliminated.
    const Vector f = system_.vector_field(r.z_return);
    const double crossing_speed = normal.dot(f);
    if (!(std::abs(crossing_speed) > 0.0)) {
      r.failure = "the orbit touches " + q + " tangentially at the return";
      return r;
    }
    const Matrix projector = identity - f * normal.transpose() / crossing_speed;
    const Matrix d_normal = frame_.C_inverse * projector * r.monodromy * frame_.C;
    const Vector w0 = frame_.C_inverse * (r.z0 - z_star);
    const Vector w1 = frame_.C_inverse * (r.z_return - z_star);
    const Vector grad_h = system_.hamiltonian_gradient(r.z0);
    const Eigen::Matrix<double, 1, S::kDimension> energy_row = grad_h.transpose() * frame_.C;
    const int m = n - 1;  // unknowns and equations
    r.residual.resize(m);
    r.jacobian.resize(m, m);
    for (int i = 0; i + 1 < m; ++i) {
      const int row = frame_.periodic[static_cast<std::size_t>(i)];
      r.residual[i] = w1[row] - w0[row];
    }
    r.residual[m - 1] = energy_above(r.z0) - energy;
    for (int j = 0; j < m; ++j) {
      const int c = frame_.unknowns[static_cast<std::size_t>(j)];
      for (int i = 0; i + 1 < m; ++i) {
        const int row = frame_.periodic[static_cast<std::size_t>(i)];
        r.jacobian(i, j) = d_normal(row, c) - (c == row ? 1.0 : 0.0);
      }
      r.jacobian(m - 1, j) = energy_row[c];
    }
    r.ok = r.residual.allFinite() && r.jacobian.allFinite();
    if (!r.ok) r.failure = "non-finite residual or jacobian";
    return r;
  }

 private:
  const typename S::System& system_;
  const OrbitFrame<S>& frame_;
  const LyapunovOrbitOptions& options_;
  Vector section_normal_;
  double saddle_energy_;
  double linear_period_;
  double time_limit_;
  double expected_period_ = 0.0;
  mutable long evaluations_ = 0;
};

// Multipliers, their error and the stability index from the monodromy matrix at z (the
// field f there): lambda_u and lambda_s the eigenvalues of largest and smallest modulus, the
// trivial pair the multiplier of the flow direction and the one the middle eigenvalues'
// product leaves (the Jordan block's eigenvalues split by the square root of M's error; the
// other centre modes' pairs have product 1).
template <class Matrix, class Vector>
void set_multipliers(const Matrix& monodromy, const Vector& z, const Vector& f,
                     LyapunovOrbit* orbit) {
  Eigen::EigenSolver<Matrix> eig(monodromy, false);
  const int n = static_cast<int>(monodromy.rows());
  std::vector<std::complex<double>> values(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) values[static_cast<std::size_t>(i)] = eig.eigenvalues()[i];
  std::sort(values.begin(), values.end(),
            [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });
  const std::complex<double> lambda_u = values.front(), lambda_s = values.back();
  const double along_flow = f.dot(monodromy * f) / f.squaredNorm();
  // The middle eigenvalues' product (their sum and product are well conditioned, unlike each
  // of them; and more accurate than an LU determinant of this non-normal matrix).
  std::complex<double> middle = values[1];
  for (int i = 2; i + 1 < n; ++i) middle *= values[static_cast<std::size_t>(i)];
  const double other = (middle / along_flow).real();
  orbit->multipliers = {lambda_u, std::max(along_flow, other), std::min(along_flow, other),
                        lambda_s};
  // The other centre pairs: the middle eigenvalues but the two nearest 1.
  std::vector<std::complex<double>> rest(values.begin() + 1, values.end() - 1);
  std::sort(rest.begin(), rest.end(),
            [](const auto& a, const auto& b) { return std::abs(a - 1.0) > std::abs(b - 1.0); });
  rest.resize(rest.size() - 2);
  orbit->other_multipliers = rest;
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

template <class S>
void fill_orbit(const typename S::System& system, const OrbitFrame<S>& frame,
                const ReturnProblem<S>& problem, const ReturnMap<S>& map,
                const typename OrbitFrame<S>::Y& y, LyapunovOrbit* orbit) {
  orbit->mode = frame.mode;
  orbit->initial_state = map.z0;
  orbit->section_coordinates = y;
  orbit->hamiltonian = system.hamiltonian(map.z0);
  orbit->energy = problem.energy_above(map.z0);
  orbit->period = map.period;
  orbit->periodicity_residual = (map.z_return - map.z0).cwiseAbs().maxCoeff();
  orbit->monodromy = map.monodromy;
  set_multipliers(map.monodromy, map.z0, typename S::Vector(system.vector_field(map.z0)), orbit);
}

void check_input(const DynamicalSystem& system, const Saddle& saddle, double energy,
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
  const int dof = system.degrees_of_freedom();
  const SymplecticNormalForm& nf = saddle.normal_form;
  if (saddle.state().size() != 2 * dof || nf.C.rows() != 2 * dof ||
      static_cast<int>(nf.omegas.size()) != dof - 1) {
    throw std::invalid_argument("lyapunov_orbit: the saddle has state dimension " +
                                format_number(static_cast<double>(saddle.state().size())) +
                                ", the system " + format_number(2 * dof));
  }
  if (options.mode > dof - 1) {
    throw std::invalid_argument("lyapunov_orbit: mode = " + format_number(options.mode) +
                                " is not a centre mode of this saddle (1 .. " +
                                format_number(dof - 1) + ")");
  }
  const double omega = nf.omegas[static_cast<std::size_t>(options.mode - 1)];
  if (!(omega > 0.0) || !(nf.lambda > 0.0)) {
    throw std::invalid_argument("lyapunov_orbit: the saddle has no centre frequency omega_p = " +
                                format(omega));
  }
  if (nf.krein_signs[static_cast<std::size_t>(options.mode - 1)] < 0) {
    throw std::invalid_argument("lyapunov_orbit: mode " + format_number(options.mode) +
                                " (omega = " + format(omega) +
                                ") has negative Krein sign: its orbits lie below the saddle's "
                                "energy, not at h > 0");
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
  if (mode < 1) return fail("mode = " + format_number(mode) + " must be >= 1");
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

Eigen::VectorXd lyapunov_section_state(const Saddle& saddle, int mode, const Eigen::VectorXd& y) {
  const int dof = saddle.degrees_of_freedom();
  if (mode < 1 || mode > dof - 1) {
    throw std::invalid_argument("lyapunov_section_state: mode = " + format_number(mode) +
                                " is not a centre mode of this saddle (1 .. " +
                                format_number(dof - 1) + ")");
  }
  if (y.size() != 2 * dof - 1) {
    throw std::invalid_argument("lyapunov_section_state: y has " +
                                format_number(static_cast<double>(y.size())) +
                                " entries, the section " + format_number(2 * dof - 1));
  }
  return OrbitFrame<detail::DynamicSpace>(saddle, mode).section_state(y);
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

template <class S>
Distance distance(const ReturnMap<S>& map, double energy, const LyapunovOrbitOptions& options) {
  if (!map.ok) return {};
  const auto& f = map.residual;
  const Eigen::Index m = f.size();
  const double energy_scale =
      std::min(options.residual_tolerance, options.energy_tolerance * std::abs(energy));
  return {f.cwiseAbs().maxCoeff(),
          std::max(f.head(m - 1).cwiseAbs().maxCoeff() / options.residual_tolerance,
                   std::abs(f[m - 1]) / energy_scale),
          std::abs(f[m - 1]) / std::abs(energy)};
}

// Newton on F(y; h) = 0 from y (no fallback).
template <class S>
LyapunovOrbit correct_orbit(const typename S::System& system, const OrbitFrame<S>& frame,
                            double energy, const LyapunovOrbitOptions& options,
                            typename OrbitFrame<S>::Y y, double expected_period = 0.0) {
  using Y = typename OrbitFrame<S>::Y;
  const auto start = Clock::now();
  ReturnProblem<S> problem(system, frame, options);
  problem.expect_period(expected_period);

  LyapunovOrbit orbit;
  orbit.mode = frame.mode;
  LyapunovSummary& s = orbit.summary;
  s.tolerance = options.residual_tolerance;
  s.energy_tolerance = options.energy_tolerance;
  ReturnMap<S> map = problem.evaluate(y, energy);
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
    Eigen::FullPivLU<typename OrbitFrame<S>::YMatrix> lu(map.jacobian);
    if (!lu.isInvertible()) {
      s.stop = LyapunovStop::kSingularJacobian;
      s.message = "the Newton matrix is singular at residual " + format(current.residual);
      break;
    }
    const Y step = -lu.solve(map.residual);
    ++s.iterations;

    // Backtracking: halve the step while the merit grows (or the orbit is lost).
    double factor = 1.0;
    ReturnMap<S> trial;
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
  if (map.ok) fill_orbit(system, frame, problem, map, y, &orbit);
  check_multipliers(options, &orbit);
  s.wall_seconds = seconds_since(start);
  return orbit;
}

// The saddle's periodic-orbit problem in normal-form coordinates w = C^-1 (z - z*): the
// orbit's size is its amplitude (sqrt(2 h / omega_k) for small h) whatever the model's units,
// and the section q_k = 0 is a coordinate plane.
template <class S>
PeriodicOrbitProblem normal_form_problem(const typename S::System& system,
                                         const OrbitFrame<S>& frame,
                                         const ReturnProblem<S>& returns,
                                         const FlowOptions& monodromy_flow) {
  using Vector = typename S::Vector;
  using Matrix = typename S::Matrix;
  const Matrix c = frame.C;
  const Matrix c_inverse = frame.C_inverse;
  const Vector z_star = frame.z_star;
  const int n = frame.dimension;
  PeriodicOrbitProblem p;
  p.dimension = n;
  p.field = [&system, c, c_inverse, z_star](const Eigen::VectorXd& w, Eigen::VectorXd* f,
                                            Eigen::MatrixXd* jacobian) {
    const Vector z = z_star + c * Vector(w);
    if (jacobian != nullptr) {
      const auto fj = system.vector_field_with_jacobian(z);
      *f = c_inverse * fj.f;
      *jacobian = c_inverse * fj.jacobian * c;
    } else {
      *f = c_inverse * system.vector_field(z);
    }
    return true;
  };
  p.integral = [&system, &returns, c, z_star](const Eigen::VectorXd& w, Eigen::VectorXd* gradient) {
    const Vector z = z_star + c * Vector(w);
    if (gradient != nullptr) *gradient = c.transpose() * system.hamiltonian_gradient(z);
    return returns.energy_above(z);
  };
  p.section_normal = Eigen::VectorXd::Unit(n, frame.mode);
  p.transition = [&system, c, c_inverse, z_star, n, monodromy_flow](
                     const Eigen::VectorXd& w, double duration, Eigen::MatrixXd* transition,
                     std::string* failure) {
    const typename S::Variational r =
        integrate_variational(system, Vector(z_star + c * Vector(w)), Matrix::Identity(n, n), 0.0,
                              duration, {}, monodromy_flow);
    if (r.flow.stop != FlowStop::kReachedEnd) {
      *failure = r.flow.message;
      return false;
    }
    *transition = c_inverse * Matrix(r.tangents_final) * c;
    return true;
  };
  return p;
}

// The linear orbit of mode k and energy h on tau in [0, 1], starting on Sigma with q_k
// decreasing.
template <class S>
std::function<Eigen::VectorXd(double)> linear_orbit(const OrbitFrame<S>& frame, double energy) {
  const double r = std::sqrt(2.0 * energy / frame.omega);
  const int n = frame.dimension, q = frame.mode, p = frame.dof + frame.mode;
  return [r, n, q, p](double tau) {
    const double phase = 2.0 * std::numbers::pi * tau;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
    w[q] = -r * std::sin(phase);
    w[p] = -r * std::cos(phase);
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

template <class S>
CollocatedOrbit collocated_orbit(const PeriodicOrbitProblem& problem, const OrbitFrame<S>& frame,
                                 double energy, const PeriodicFamilyOptions& family) {
  CollocatedOrbit r;
  const double linear_period = frame.linear_period();
  double h0 = energy;
  for (int quarter = 0; quarter < 40; ++quarter, h0 *= 0.25) {
    PeriodicOrbitCorrection c = correct_periodic_orbit(problem, linear_orbit(frame, h0),
                                                       linear_period, h0, family.collocation);
    r.iterations += c.orbit.newton_iterations;
    // Far from the linear orbit collocation may converge to another periodic orbit: the start
    // must stay close to the linear one (period within 5 %, amplitude within 20 %).
    const double amplitude = c.orbit.values.cwiseAbs().maxCoeff();
    const double r_linear = std::sqrt(2.0 * h0 / frame.omega);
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
template <class S>
LyapunovOrbit collocation_orbit(const typename S::System& system, const OrbitFrame<S>& frame,
                                const ReturnProblem<S>& returns,
                                const PeriodicOrbitProblem& problem,
                                const PeriodicOrbitSolution& solution,
                                const CollocationStart& options) {
  using Vector = typename S::Vector;
  using Matrix = typename S::Matrix;
  const auto start = Clock::now();
  LyapunovOrbit orbit;
  orbit.mode = frame.mode;
  const Vector w0 = Vector(solution.initial_state());
  const Vector initial_state = frame.z_star + frame.C * w0;
  orbit.initial_state = initial_state;
  orbit.section_coordinates = frame.section_coordinates(w0);
  orbit.hamiltonian = system.hamiltonian(initial_state);
  orbit.energy = returns.energy_above(initial_state);
  orbit.period = solution.period;
  const Matrix& c = frame.C;
  const Matrix& c_inverse = frame.C_inverse;
  const int n = frame.dimension;
  const OrbitMonodromy base = orbit_monodromy(problem, solution);
  const Vector z_base = frame.z_star + c * Vector(base.state);
  const Matrix monodromy_base = c * Matrix(base.matrix) * c_inverse;
  set_multipliers(monodromy_base, z_base, Vector(system.vector_field(z_base)), &orbit);
  // The monodromy at z0 itself (the stable tube's eigenvector is taken there).
  orbit.monodromy = monodromy_base;
  std::string monodromy_note = base.message;
  if (base.mesh_point != 0 || !base.from_flow) {
    const typename S::Variational at_start =
        integrate_variational(system, initial_state, Matrix::Identity(n, n), 0.0, orbit.period, {},
                              options.monodromy_flow);
    if (at_start.flow.stop == FlowStop::kReachedEnd) {
      orbit.monodromy = Matrix(at_start.tangents_final);
    } else {
      orbit.monodromy = c * Matrix(collocation_monodromy(problem, solution)) * c_inverse;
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
  const auto flow =
      integrate(system, initial_state, 0.0, orbit.period, {}, options.periodicity_flow);
  s.integrations = 1;
  if (!flow.ok()) {
    s.stop = LyapunovStop::kNoReturn;
    s.message = "the check integration over the period failed: " + flow.message;
    orbit.periodicity_residual = INFINITY;
  } else {
    orbit.periodicity_residual = (flow.z_final - initial_state).cwiseAbs().maxCoeff();
    const double size = std::max(initial_state.cwiseAbs().maxCoeff(),
                                 (initial_state - frame.z_star).cwiseAbs().maxCoeff());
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

template <class S>
LyapunovOrbit find_orbit(const typename S::System& system, const Saddle& saddle, double energy,
                         const LyapunovOrbitOptions& options,
                         const std::optional<Eigen::VectorXd>& guess) {
  using Y = typename OrbitFrame<S>::Y;
  const OrbitFrame<S> frame(saddle, options.mode);
  if (guess) return correct_orbit(system, frame, energy, options, Y(*guess));
  const auto start = Clock::now();
  const ReturnProblem<S> returns(system, frame, options);
  const CollocationStart defaults;
  const PeriodicOrbitProblem problem =
      normal_form_problem(system, frame, returns, defaults.monodromy_flow);
  const CollocatedOrbit c = collocated_orbit(problem, frame, energy, defaults.continuation);
  if (!c.orbit) {
    LyapunovOrbit failed;
    failed.mode = frame.mode;
    failed.summary.stop = LyapunovStop::kMaxIterations;
    failed.summary.message = "collocation: " + c.message;
    failed.summary.iterations = c.iterations;
    failed.summary.tolerance = options.residual_tolerance;
    failed.summary.energy_tolerance = options.energy_tolerance;
    failed.summary.multiplier_tolerance = options.multiplier_tolerance;
    failed.summary.wall_seconds = seconds_since(start);
    return failed;
  }
  const typename S::Vector w0 = typename S::Vector(c.orbit->initial_state());
  LyapunovOrbit orbit =
      correct_orbit(system, frame, energy, options, frame.section_coordinates(w0), c.orbit->period);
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
    orbit = collocation_orbit(system, frame, returns, problem, *c.orbit, family);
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

}  // namespace

LyapunovOrbit lyapunov_orbit(const DynamicalSystem& system, const Saddle& saddle, double energy,
                             const LyapunovOrbitOptions& options,
                             const std::optional<Eigen::VectorXd>& guess) {
  check_input(system, saddle, energy, options);
  if (guess) {
    if (guess->size() != system.state_dimension() - 1) {
      throw std::invalid_argument(
          "lyapunov_orbit: the guess has " + format_number(static_cast<double>(guess->size())) +
          " section coordinates, the section " + format_number(system.state_dimension() - 1));
    }
    if (!guess->allFinite()) throw std::invalid_argument("lyapunov_orbit: the guess is not finite");
  }
  return detail::with_state_space(system, [&](auto space, const auto& typed) {
    return find_orbit<decltype(space)>(typed, saddle, energy, options, guess);
  });
}

}  // namespace escape
