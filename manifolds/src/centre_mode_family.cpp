#include "escape/manifolds/centre_mode_family.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "escape/core/flow.hpp"
#include "escape/core/format.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Each centre mode's weight in (q_c, p_c): the share of its two columns' norm there.
std::vector<double> out_of_plane_weights(const Saddle& saddle, int coordinate) {
  const int n = saddle.degrees_of_freedom();
  if (coordinate < 0 || coordinate >= n) {
    throw std::invalid_argument("centre mode: coordinate " + format_number(coordinate) +
                                " outside 0 .. " + format_number(n - 1));
  }
  const MatrixXd& c = saddle.normal_form.C;
  std::vector<double> weights;
  for (int k = 1; k < n; ++k) {
    double inside = 0.0, total = 0.0;
    for (const int column : {k, n + k}) {
      inside += c(coordinate, column) * c(coordinate, column) +
                c(n + coordinate, column) * c(n + coordinate, column);
      total += c.col(column).squaredNorm();
    }
    weights.push_back(inside / total);
  }
  return weights;
}

// Below this fraction of max(1, |H(z*)|) the difference H(z) - H(z*) keeps fewer than ten
// digits of h (its round-off is ~2e-16 |H(z*)|): there h is integrated instead.
constexpr double kDirectEnergyFraction = 1e-6;

// h = H(z* + x) - H(z*), accurate relative to h also for tiny orbits: below the fraction
// above, the integral over t in [0, 1] of grad H(z* + t x) . x (8-point Gauss-Legendre; the
// segment is short against the distance to any singularity of H).
double energy_above_saddle(const DynamicalSystem& system, const VectorXd& z_star, double h_star,
                           const VectorXd& x) {
  const double direct = system.hamiltonian(z_star + x) - h_star;
  if (std::abs(direct) > kDirectEnergyFraction * std::max(1.0, std::abs(h_star))) return direct;
  static constexpr std::array<double, 4> kNodes = {0.1834346424956498, 0.5255324099163290,
                                                   0.7966664774136267, 0.9602898564975363};
  static constexpr std::array<double, 4> kWeights = {0.3626837833783620, 0.3137066458778873,
                                                     0.2223810344533745, 0.1012285362903763};
  double sum = 0.0;
  for (std::size_t k = 0; k < kNodes.size(); ++k) {
    for (const double t : {0.5 * (1.0 - kNodes[k]), 0.5 * (1.0 + kNodes[k])}) {
      sum += kWeights[k] * system.hamiltonian_gradient(z_star + t * x).dot(x);
    }
  }
  return 0.5 * sum;
}

void check_mode(const Saddle& saddle, int mode) {
  const int n = saddle.degrees_of_freedom();
  if (mode < 1 || mode >= n) {
    throw std::invalid_argument("centre mode " + format_number(mode) + " outside 1 .. " +
                                format_number(n - 1));
  }
}

void check_options(const CentreModeFamilyOptions& options) {
  std::string error;
  if (!(options.periodicity_tolerance > 0.0) || !std::isfinite(options.periodicity_tolerance)) {
    error = "periodicity_tolerance = " + format_number(options.periodicity_tolerance) +
            " must be positive and finite";
  } else if (options.max_mesh_doublings < 0 || options.max_mesh_doublings > 10) {
    error =
        "max_mesh_doublings = " + format_number(options.max_mesh_doublings) + " must be in [0, 10]";
  } else if (!options.periodicity_flow.IsValid(&error) ||
             options.periodicity_flow.method != FlowMethod::kDop853) {
    error = "periodicity_flow: " + (error.empty() ? "the N-DOF flow needs method dop853" : error);
  }
  if (!error.empty()) throw std::invalid_argument("centre_mode_family: " + error);
}

std::vector<PeriodicityCheck> periodicity_checks(const DynamicalSystem& system,
                                                 const Saddle& saddle,
                                                 const std::vector<PeriodicOrbitSolution>& orbits,
                                                 const CentreModeFamilyOptions& options) {
  std::vector<PeriodicityCheck> checks;
  checks.reserve(orbits.size());
  for (const PeriodicOrbitSolution& o : orbits) {
    const VectorXd x0 = o.initial_state();
    const VectorXd z0 = saddle.state() + x0;
    PeriodicityCheck c;
    c.size = std::max(z0.cwiseAbs().maxCoeff(), x0.cwiseAbs().maxCoeff());
    const FlowResult flow = integrate(system, z0, 0.0, o.period, {}, options.periodicity_flow);
    c.residual =
        flow.stop == FlowStop::kReachedEnd ? (flow.z_final - z0).cwiseAbs().maxCoeff() : INFINITY;
    c.periodic = c.residual <= options.periodicity_tolerance * c.size;
    checks.push_back(c);
  }
  return checks;
}

// The family's checks on the flow, multipliers and special points. With `retry` (the mesh may
// still be doubled) a family with orbits that are not periodic is returned without its
// multipliers: it is computed again, and the monodromies are the costly part.
CentreModeFamily finish(const DynamicalSystem& system, const Saddle& saddle,
                        const PeriodicOrbitProblem& problem, PeriodicFamily family,
                        const CentreModeFamilyOptions& options, bool retry) {
  CentreModeFamily out;
  out.family = std::move(family);
  out.mesh_intervals = options.continuation.collocation.intervals;
  const bool reached = out.family.summary.stop == PeriodicFamilyStop::kTargetReached;
  out.message = out.family.summary.BriefReport();
  out.periodicity = periodicity_checks(system, saddle, out.family.orbits, options);
  out.reported_periodicity = periodicity_checks(system, saddle, out.family.reported, options);
  int not_periodic = 0;
  double worst_residual = 0.0;
  for (const auto* list : {&out.periodicity, &out.reported_periodicity}) {
    for (const PeriodicityCheck& c : *list) {
      if (!c.periodic) {
        ++not_periodic;
        worst_residual = std::max(worst_residual, c.residual);
      }
    }
  }
  if (not_periodic > 0 && retry) {
    out.message += "; orbits not periodic on the flow";
    return out;
  }
  out.multipliers = orbit_multipliers(problem, out.family.orbits);
  out.reported_multipliers = orbit_multipliers(problem, out.family.reported);
  int inaccurate = 0;
  double worst_h = 0.0;
  for (const auto* list : {&out.multipliers, &out.reported_multipliers}) {
    const auto& orbits = list == &out.multipliers ? out.family.orbits : out.family.reported;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const double e = (*list)[i].error;
      if (!(e <= options.multiplier_tolerance)) ++inaccurate;
      if (!(e <= out.max_multiplier_error)) {
        out.max_multiplier_error = e;
        worst_h = orbits[i].parameter;
      }
    }
  }
  out.complete = reached && inaccurate == 0 && not_periodic == 0;
  if (not_periodic > 0) {
    out.message += "; " + format_number(not_periodic) +
                   " orbits not periodic on the flow (largest residual " +
                   format_number(worst_residual) + ", above " +
                   format_number(options.periodicity_tolerance) + " x the orbit's size)";
  }
  if (inaccurate > 0) {
    out.message += "; multipliers inaccurate on " + format_number(inaccurate) +
                   " orbits (largest error " + format_number(out.max_multiplier_error) +
                   " at h = " + format_number(worst_h) + ", above " +
                   format_number(options.multiplier_tolerance) + ")";
  }
  if (!out.family.orbits.empty()) {
    out.special_points =
        floquet_special_points(problem, out.family, out.multipliers, options.bifurcations);
  }
  return out;
}

}  // namespace

int centre_mode_in_plane(const Saddle& saddle, int coordinate) {
  const std::vector<double> w = out_of_plane_weights(saddle, coordinate);
  return 1 + static_cast<int>(std::min_element(w.begin(), w.end()) - w.begin());
}

int centre_mode_out_of_plane(const Saddle& saddle, int coordinate) {
  const std::vector<double> w = out_of_plane_weights(saddle, coordinate);
  return 1 + static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
}

VectorXd coordinate_reflection(int degrees_of_freedom, int coordinate) {
  if (coordinate < 0 || coordinate >= degrees_of_freedom) {
    throw std::invalid_argument("coordinate_reflection: coordinate " + format_number(coordinate) +
                                " outside 0 .. " + format_number(degrees_of_freedom - 1));
  }
  VectorXd r = VectorXd::Ones(2 * degrees_of_freedom);
  r[coordinate] = -1.0;
  r[degrees_of_freedom + coordinate] = -1.0;
  return r;
}

FlowOptions centre_mode_monodromy_flow() {
  FlowOptions f = dop853_flow_options();
  f.relative_tolerance = 1e-13;
  f.absolute_tolerance = 1e-15;
  return f;
}

PeriodicOrbitProblem centre_mode_problem(const DynamicalSystem& system, const Saddle& saddle,
                                         int mode, const FlowOptions& monodromy_flow) {
  check_mode(saddle, mode);
  if (!system.is_conservative()) {
    throw std::invalid_argument(
        "centre_mode_problem: the system is not conservative (periodic-orbit families need "
        "zero damping / drag)");
  }
  std::string flow_error;
  if (!monodromy_flow.IsValid(&flow_error) || monodromy_flow.method != FlowMethod::kDop853) {
    throw std::invalid_argument(
        "centre_mode_problem: monodromy_flow: " +
        (flow_error.empty() ? "the N-DOF flow needs method dop853" : flow_error));
  }
  PeriodicOrbitProblem p;
  p.dimension = system.state_dimension();
  const VectorXd& z_star = saddle.state();
  const double h_star = system.hamiltonian(z_star);
  p.field = [&system, &z_star](const VectorXd& x, VectorXd* f, MatrixXd* jacobian) {
    const VectorXd z = z_star + x;
    *f = system.vector_field(z);
    if (jacobian != nullptr) *jacobian = system.vector_field_jacobian(z);
    return true;
  };
  p.integral = [&system, &z_star, h_star](const VectorXd& x, VectorXd* gradient) {
    const VectorXd z = z_star + x;
    if (gradient != nullptr) *gradient = system.hamiltonian_gradient(z);
    return energy_above_saddle(system, z_star, h_star, x);
  };
  p.section_normal = saddle.normal_form.C_inverse.row(mode).transpose();
  p.section_offset = 0.0;
  p.transition = [&system, &z_star, monodromy_flow](const VectorXd& x, double duration,
                                                    MatrixXd* transition, std::string* failure) {
    const int n = static_cast<int>(x.size());
    const VariationalResult r = integrate_variational(system, z_star + x, MatrixXd::Identity(n, n),
                                                      0.0, duration, {}, monodromy_flow);
    if (r.flow.stop != FlowStop::kReachedEnd) {
      *failure = r.flow.message;
      return false;
    }
    *transition = r.tangents_final;
    return true;
  };
  return p;
}

namespace {

// The linear orbit of mode k at energy h on tau in [0, 1]: q_k = 0 and decreasing at tau = 0.
std::function<VectorXd(double)> linear_orbit(const Saddle& saddle, int mode, double energy) {
  const int n = saddle.degrees_of_freedom();
  const VectorXd cq = saddle.normal_form.C.col(mode);
  const VectorXd cp = saddle.normal_form.C.col(n + mode);
  const double omega = saddle.normal_form.omegas[static_cast<std::size_t>(mode - 1)];
  const double sign = saddle.normal_form.krein_signs[static_cast<std::size_t>(mode - 1)];
  const double r = std::sqrt(2.0 * energy * sign / omega);
  return [cq, cp, sign, r](double tau) {
    const double a = 2.0 * std::numbers::pi * tau;
    return VectorXd(r * (-std::sin(a) * cq - sign * std::cos(a) * cp));
  };
}

struct StartOrbit {
  std::optional<PeriodicOrbitSolution> orbit;  // converged at h_start
  int iterations = 0;                          // Newton iterations before the family's
  std::string message;                         // how it was found, when not directly
};

// The first orbit at h: corrected from the linear orbit at h or, when that fails (too far from
// the saddle for the linear guess), at h / 4, h / 16, ... and continued from there to h. Far
// from the linear orbit collocation may converge to another periodic orbit: a start must stay
// close to the linear one (period within 5 %, normal-form amplitude within 20 %).
StartOrbit start_orbit(const PeriodicOrbitProblem& problem, const Saddle& saddle, int mode,
                       double energy, const PeriodicFamilyOptions& family) {
  const double omega = saddle.normal_form.omegas[static_cast<std::size_t>(mode - 1)];
  const double sign = saddle.normal_form.krein_signs[static_cast<std::size_t>(mode - 1)];
  const double linear_period = 2.0 * std::numbers::pi / omega;
  StartOrbit r;
  std::optional<PeriodicOrbitSolution> first;
  std::string failure;
  double h0 = energy;
  for (int quarter = 0; quarter < 40; ++quarter, h0 *= 0.25) {
    const PeriodicOrbitCorrection c = correct_periodic_orbit(
        problem, linear_orbit(saddle, mode, h0), linear_period, h0, family.collocation);
    r.iterations += c.orbit.newton_iterations;
    const double amplitude = (saddle.normal_form.C_inverse * c.orbit.values).cwiseAbs().maxCoeff();
    const double r_linear = std::sqrt(2.0 * h0 * sign / omega);
    if (c.converged() && std::abs(c.orbit.period - linear_period) <= 0.05 * linear_period &&
        std::abs(amplitude - r_linear) <= 0.2 * r_linear) {
      first = c.orbit;
      break;
    }
    failure = "from the linear orbit at h = " + format_number(h0) + ": " +
              (c.converged() ? "converged far from the linear orbit (period " +
                                   format_number(c.orbit.period) + ")"
                             : to_string(c.stop) + ", " + c.message);
  }
  if (!first) {
    r.message = "no energy down to h / 4^40 converged from the linear orbit (last " + failure + ")";
    return r;
  }
  if (h0 == energy) {
    r.iterations = 0;  // the start is the family's first orbit, its iterations counted there
    r.orbit = first;
    return r;
  }
  PeriodicFamilyOptions options = family;
  options.target = energy;
  options.report_parameters.clear();
  options.progress = nullptr;
  const PeriodicFamily f = continue_periodic_family(problem, *first, options);
  r.iterations += f.summary.newton_iterations;
  if (f.summary.stop != PeriodicFamilyStop::kTargetReached) {
    r.message =
        "continuation from h = " + format_number(h0) + " stopped: " + f.summary.BriefReport();
    return r;
  }
  r.orbit = f.orbits.back();
  r.message = "was continued by collocation from h = " + format_number(h0) + " (" +
              format_number(f.summary.steps) + " steps)";
  return r;
}

}  // namespace

namespace {

CentreModeFamily family_on_mesh(const DynamicalSystem& system, const Saddle& saddle, int mode,
                                double h_start, double h_end,
                                const CentreModeFamilyOptions& options, bool retry) {
  const PeriodicOrbitProblem problem =
      centre_mode_problem(system, saddle, mode, options.monodromy_flow);
  const double sign = saddle.normal_form.krein_signs[static_cast<std::size_t>(mode - 1)];
  if (!(h_start * sign > 0.0) || !(h_end * sign > 0.0) || !std::isfinite(h_start) ||
      !std::isfinite(h_end) || h_start == h_end) {
    throw std::invalid_argument("centre_mode_family: energies h_start = " + format_number(h_start) +
                                ", h_end = " + format_number(h_end) +
                                " must be finite, different and of the mode's Krein sign " +
                                format_number(sign));
  }
  const StartOrbit start = start_orbit(problem, saddle, mode, h_start, options.continuation);
  if (!start.orbit) {
    CentreModeFamily out;
    out.message =
        "the first orbit (h = " + format_number(h_start) + ") did not converge: " + start.message;
    return out;
  }
  PeriodicFamilyOptions continuation = options.continuation;
  continuation.target = h_end;
  CentreModeFamily out =
      finish(system, saddle, problem, continue_periodic_family(problem, *start.orbit, continuation),
             options, retry);
  out.family.summary.newton_iterations += start.iterations;
  if (!start.message.empty()) out.message += "; the first orbit " + start.message;
  return out;
}

}  // namespace

CentreModeFamily centre_mode_family(const DynamicalSystem& system, const Saddle& saddle, int mode,
                                    double h_start, double h_end,
                                    const CentreModeFamilyOptions& options) {
  check_options(options);
  CentreModeFamilyOptions current = options;
  CentreModeFamily family;
  for (int doubling = 0;; ++doubling) {
    const bool last =
        doubling == options.max_mesh_doublings ||
        current.continuation.collocation.intervals > CollocationOptions::kMaxIntervals / 2;
    family = family_on_mesh(system, saddle, mode, h_start, h_end, current, !last);
    const auto not_periodic = [](const PeriodicityCheck& c) { return !c.periodic; };
    const bool periodic =
        std::none_of(family.periodicity.begin(), family.periodicity.end(), not_periodic) &&
        std::none_of(family.reported_periodicity.begin(), family.reported_periodicity.end(),
                     not_periodic);
    if (periodic || last) break;
    current.continuation.collocation.intervals *= 2;
  }
  if (family.mesh_intervals != options.continuation.collocation.intervals &&
      family.mesh_intervals != 0) {
    family.message += "; mesh doubled to " + format_number(family.mesh_intervals) +
                      " intervals (periodicity check on the flow)";
  }
  return family;
}

CentreModeFamily switched_centre_mode_family(const DynamicalSystem& system, const Saddle& saddle,
                                             int mode, const FloquetSpecialPoint& branch_point,
                                             const VectorXd& reflection, double amplitude,
                                             double h_end, const CentreModeFamilyOptions& options) {
  const PeriodicOrbitProblem problem =
      centre_mode_problem(system, saddle, mode, options.monodromy_flow);
  if (branch_point.type != FloquetPointType::kBranchPoint || !branch_point.located()) {
    throw std::invalid_argument("switched_centre_mode_family: the point (" + branch_point.message +
                                ") is not a located branch point");
  }
  BranchSwitchOptions s;
  s.amplitude = amplitude;
  s.continuation = options.continuation;
  s.continuation.target = h_end;
  const BranchSwitch sw = switch_branch(problem, branch_point.orbit, reflection, s);
  if (!sw.first.converged()) {
    CentreModeFamily out;
    out.message = sw.message;
    return out;
  }
  check_options(options);
  CentreModeFamily out = finish(system, saddle, problem, sw.branch, options, false);
  out.message =
      "switched at h = " + format_number(branch_point.orbit.parameter) + ": " + out.message;
  return out;
}

}  // namespace escape
