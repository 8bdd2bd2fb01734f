#include "escape/continuation/equilibrium_family.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "escape/continuation/ceres_corrector.hpp"
#include "escape/continuation/newton_corrector.hpp"
#include "escape/core/errors.hpp"
#include "escape/core/format.hpp"
#include "escape/core/linearization.hpp"

namespace escape {
namespace {

std::string format(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

void check(bool valid, const std::string& what) {
  if (!valid) throw std::invalid_argument("continue_equilibrium: " + what);
}

// F(z, s) = f(z; s) with [df/dz | df/ds]; an exception of the model (a parameter out of
// its range) makes the evaluation fail, with its message as the reason, instead of ending
// the run.
ProblemFunction equilibrium_function(const SystemAtParameter& system_at, double relative_step) {
  return [&system_at, relative_step](const Eigen::VectorXd& z, double s, Eigen::VectorXd* residual,
                                     Eigen::MatrixXd* jacobian) {
    const std::unique_ptr<DynamicalSystem> system = system_at(s);
    if (!system) return false;
    *residual = system->vector_field(z);
    if (jacobian != nullptr) {
      const double h = relative_step * std::max(1.0, std::abs(s));
      // Central difference, or one-sided at the edge of the model's range (e.g. a drag
      // coefficient continued from c_h = 0, where s - h is rejected by the model).
      auto try_system = [&system_at](double value) -> std::unique_ptr<DynamicalSystem> {
        try {
          return system_at(value);
        } catch (const std::exception&) {
          return nullptr;
        }
      };
      double s_plus = s + h;
      double s_minus = s - h;
      std::unique_ptr<DynamicalSystem> plus = try_system(s_plus);
      std::unique_ptr<DynamicalSystem> minus = try_system(s_minus);
      if (!minus && plus) {
        s_minus = s;
        minus = system_at(s);
      } else if (!plus && minus) {
        s_plus = s;
        plus = system_at(s);
      }
      if (!plus || !minus) return false;
      const Eigen::Index n = z.size();
      jacobian->resize(n, n + 1);
      jacobian->leftCols(n) = system->vector_field_jacobian(z);
      jacobian->col(n) = (plus->vector_field(z) - minus->vector_field(z)) / (s_plus - s_minus);
    }
    return true;
  };
}

// Eigenvalues of df/dz; NaN (which the engine reports as a failed point) if the model throws.
StabilityFunction equilibrium_stability(const SystemAtParameter& system_at) {
  return [&system_at](const Eigen::VectorXd& z, double s) -> Eigen::VectorXcd {
    try {
      const std::unique_ptr<DynamicalSystem> system = system_at(s);
      if (system) {
        const Eigen::EigenSolver<Eigen::MatrixXd> solver(system->vector_field_jacobian(z), false);
        if (solver.info() == Eigen::Success) return solver.eigenvalues();
      }
    } catch (const std::exception&) {
    }
    return Eigen::VectorXcd::Constant(z.size(), std::numeric_limits<double>::quiet_NaN());
  };
}

std::optional<SaddleRates> saddle_rates(const DynamicalSystem& system, const Eigen::VectorXd& z,
                                        const SymplecticNormalFormOptions& options) {
  try {
    const Linearization linearization = linearize(system, z);
    const SymplecticNormalForm form =
        symplectic_normal_form(linearization.M, linearization.D, options);
    return SaddleRates{form.lambda, form.omegas};
  } catch (const SpectrumError&) {
    return std::nullopt;
  }
}

// q1 .. qN, p1 .. pN.
std::vector<std::string> canonical_names(int degrees_of_freedom) {
  std::vector<std::string> names;
  for (const char* kind : {"q", "p"}) {
    for (int i = 1; i <= degrees_of_freedom; ++i) names.push_back(kind + format_number(i));
  }
  return names;
}

}  // namespace

bool EquilibriumContinuationOptions::IsValid(std::string* error) const {
  if (!continuation.IsValid(error)) return false;
  if (!(parameter_difference_step > 0.0) || !std::isfinite(parameter_difference_step)) {
    if (error != nullptr) {
      *error = "parameter_difference_step (" + format(parameter_difference_step) +
               ") must be positive and finite";
    }
    return false;
  }
  return normal_form.IsValid(error);
}

EquilibriumBranch continue_equilibrium(const SystemAtParameter& system_at,
                                       const Eigen::VectorXd& z0, double s0, double s_target,
                                       const EquilibriumContinuationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) {
    throw std::invalid_argument("continue_equilibrium: invalid options: " + error);
  }
  check(static_cast<bool>(system_at), "system_at is empty");
  check(std::isfinite(s0), "s0 (" + format(s0) + ") is not finite");
  check(std::isfinite(s_target), "s_target (" + format(s_target) + ") is not finite");
  check(s_target != s0, "s_target (" + format(s_target) + ") equals s0: nothing to continue");
  const std::unique_ptr<DynamicalSystem> start = system_at(s0);
  check(start != nullptr, "system_at(s0) returned no system");
  const int dof = start->degrees_of_freedom();
  check(z0.size() == start->state_dimension(),
        "the start equilibrium z0 has " + format_number(static_cast<double>(z0.size())) +
            " components, the state of the system's " + format_number(dof) +
            " degrees of freedom " + format_number(start->state_dimension()));
  check(z0.allFinite(), "the start equilibrium z0 has a non-finite component");

  ContinuationProblem problem;
  problem.function = equilibrium_function(system_at, options.parameter_difference_step);
  problem.stability = equilibrium_stability(system_at);
  problem.parameter_name = options.parameter_name;
  problem.state_names = canonical_names(dof);

  ContinuationOptions continuation = options.continuation;
  continuation.target_parameter = s_target;

  EquilibriumBranch family;
  if (options.corrector == EquilibriumCorrector::kCeres) {
    family.branch = continue_branch(problem, z0, s0, continuation, CeresCorrector());
  } else {
    family.branch = continue_branch(problem, z0, s0, continuation, NewtonCorrector());
  }
  family.saddle.reserve(family.branch.points.size());
  for (const BranchPoint& point : family.branch.points) {
    const std::unique_ptr<DynamicalSystem> system = system_at(point.parameter);
    family.saddle.push_back(saddle_rates(*system, point.state, options.normal_form));
  }
  return family;
}

void check_columns(const EquilibriumBranch& family, const std::string& writer) {
  const std::size_t n = family.branch.points.size();
  if (family.saddle.size() != n) {
    throw std::invalid_argument(writer + ": " + format_number(family.saddle.size()) +
                                " saddle entries for " + format_number(n) + " points");
  }
  const int frequencies = family.centre_frequency_count();
  for (const std::optional<SaddleRates>& rates : family.saddle) {
    if (rates && rates->omegas.size() != static_cast<std::size_t>(frequencies)) {
      throw std::invalid_argument(
          writer + ": a saddle with " + format_number(rates->omegas.size()) +
          " centre frequencies on a branch of " + format_number(family.degrees_of_freedom()) +
          " degrees of freedom (" + format_number(frequencies) + " expected)");
    }
  }
  for (const PointQuantity& q : family.quantities) {
    if (q.values.size() != n) {
      throw std::invalid_argument(writer + ": quantity '" + q.name + "' has " +
                                  format_number(q.values.size()) + " values for " +
                                  format_number(n) + " points");
    }
  }
}

void add_point_quantities(EquilibriumBranch& family, const std::vector<std::string>& names,
                          const PointQuantityFunction& f) {
  if (names.empty()) throw std::invalid_argument("add_point_quantities: no quantity names");
  if (!f) throw std::invalid_argument("add_point_quantities: empty quantity function");
  for (const std::string& name : names) {
    const bool taken = name == family.branch.parameter_name ||
                       std::any_of(family.quantities.begin(), family.quantities.end(),
                                   [&name](const PointQuantity& q) { return q.name == name; });
    if (name.empty() || taken) {
      throw std::invalid_argument("add_point_quantities: quantity name '" + name +
                                  "' is empty or already used on this branch");
    }
  }
  std::vector<PointQuantity> added(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) added[k].name = names[k];
  for (const BranchPoint& point : family.branch.points) {
    const std::optional<std::vector<double>> values = f(point.state, point.parameter);
    if (values && values->size() != names.size()) {
      throw std::invalid_argument("add_point_quantities: the function returned " +
                                  format_number(values->size()) + " values for " +
                                  format_number(names.size()) + " names");
    }
    for (std::size_t k = 0; k < names.size(); ++k) {
      added[k].values.push_back(values ? std::optional<double>((*values)[k]) : std::nullopt);
    }
  }
  family.quantities.insert(family.quantities.end(), added.begin(), added.end());
}

}  // namespace escape
