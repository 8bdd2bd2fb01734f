#pragma once
// A family of equilibria f(z; s) = 0 of a system of any number N >= 2 of degrees of freedom
// that depends on a parameter s (a tilt, a drag coefficient, a rotation rate), continued in s
// from a known equilibrium:
//
//   auto system_at = [](double s) { return make_system(MyModel({.tilt = s})); };
//   const Equilibrium eq = solve_equilibrium(*system_at(s0), guess);
//   const EquilibriumBranch family = continue_equilibrium(system_at, eq.state, s0, s1);
//
// F(z, s) is the vector field of system_at(s) at z (z of size 2N). dF/dz is its exact
// Jacobian (automatic differentiation in the model); dF/ds is a central difference in s,
// because a system is rebuilt for every parameter value and exposes no derivative with
// respect to it, and one scalar direction costs only two extra vector-field evaluations
// (truncation and round-off ~1e-10, which slows Newton slightly but moves no point: the
// residual F itself is exact). The corrector is Ceres, as for the first equilibrium. The
// stability of each point comes from the eigenvalues of the vector-field Jacobian, so a
// saddle turning into a center at a fold is reported as a branch/saddle-node point; the
// saddle's rates come from the N-DOF symplectic normal form (symplectic_normal_form.hpp).

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "escape/continuation/branch.hpp"
#include "escape/continuation/continuation.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape {

// The system at parameter value s. It may throw (e.g. std::invalid_argument from a
// model's validation) where s is out of the model's range: that point then counts as a
// failed evaluation, so the step is retried shorter. Give that range as
// options.continuation.parameter_range (a model's ParameterSpec::range) and the branch stops
// on its end instead (ContinuationStopReason::kParameterRangeEnd).
using SystemAtParameter = std::function<std::unique_ptr<DynamicalSystem>(double s)>;

enum class EquilibriumCorrector { kCeres, kNewton };

struct EquilibriumContinuationOptions {
  // Its target_parameter is overwritten by the s_target argument.
  ContinuationOptions continuation;
  EquilibriumCorrector corrector = EquilibriumCorrector::kCeres;
  // dF/ds = (f(z; s + h) - f(z; s - h)) / (2 h), h = relative step * max(1, |s|).
  double parameter_difference_step = 1e-6;
  std::string parameter_name = "s";
  SymplecticNormalFormOptions normal_form;

  bool IsValid(std::string* error) const;
};

// The rates of an index-1 saddle x centre^(N-1) (see SymplecticNormalForm): the saddle's
// lambda and the centre frequencies omega_2 <= ... <= omega_N.
struct SaddleRates {
  double lambda = 0.0;
  std::vector<double> omegas;  // N - 1 of them, ascending

  // The first (smallest) centre frequency: the paper's omega_p in 2 DOF.
  double omega_p() const { return omegas.at(0); }
};

// A named quantity of a model evaluated at every point of a branch (e.g. the PCR3BP's
// effective coefficients b1, b2, b3); values[i] belongs to branch.points[i], empty where
// the point has no such value.
struct PointQuantity {
  std::string name;
  std::vector<std::optional<double>> values;
};

struct EquilibriumBranch {
  // States z = (q1, .., qN, p1, .., pN), stability from the vector-field Jacobian.
  Branch branch;
  // saddle[i] belongs to branch.points[i]: the rates when symplectic_normal_form succeeds
  // there, empty where the equilibrium is no index-1 saddle (it threw SpectrumError).
  std::vector<std::optional<SaddleRates>> saddle;
  // Extra per-point columns, in order (see add_point_quantities); none by default.
  std::vector<PointQuantity> quantities;

  const Eigen::VectorXd& state(std::size_t i) const { return branch.points.at(i).state; }
  // N, from the state's names (2N of them).
  int degrees_of_freedom() const { return static_cast<int>(branch.state_names.size()) / 2; }
  // The centre frequencies of each of its saddles: N - 1 (one for branches of fewer than
  // 2 DOF, built by hand).
  int centre_frequency_count() const { return std::max(1, degrees_of_freedom() - 1); }
};

// For the writers (branch_csv.hpp, branch_json.hpp): throws std::invalid_argument, its
// message starting with `writer`, unless there is one saddle entry and one value of each
// quantity per point and every saddle has centre_frequency_count() frequencies.
void check_columns(const EquilibriumBranch& family, const std::string& writer);

// The values of `names` at one point (state z, parameter s), in the same order, or
// std::nullopt where they are not defined there.
using PointQuantityFunction =
    std::function<std::optional<std::vector<double>>(const Eigen::VectorXd& z, double s)>;

// Evaluates f at every point of the branch and appends one PointQuantity per name.
// Throws std::invalid_argument for an empty name list, a name that is already a
// quantity or the parameter's name, an empty f, or f returning the wrong number of values.
void add_point_quantities(EquilibriumBranch& family, const std::vector<std::string>& names,
                          const PointQuantityFunction& f);

// Throws std::invalid_argument for invalid options, an empty system_at, a non-finite s0 or
// s_target, s_target == s0, a null system_at(s0), a z0 whose size is not that system's 2N or
// that is not finite (see continue_branch for the rest); an exception of system_at(s0)
// propagates.
EquilibriumBranch continue_equilibrium(const SystemAtParameter& system_at,
                                       const Eigen::VectorXd& z0, double s0, double s_target,
                                       const EquilibriumContinuationOptions& options = {});

}  // namespace escape
