#include "escape/continuation/floquet_bifurcation.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "escape/core/format.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The orbit (1 - w) a + w b on b's mesh, for the correction at s between theirs.
PeriodicOrbitSolution interpolated(const PeriodicOrbitSolution& a, const PeriodicOrbitSolution& b,
                                   double w) {
  PeriodicOrbitSolution g = b;
  const int m = b.degree;
  for (int j = 0; j < b.intervals(); ++j) {
    for (int k = 0; k < m; ++k) {
      const double tau = b.mesh[j] + (b.mesh[j + 1] - b.mesh[j]) * k / m;
      g.values.col(j * m + k) = (1.0 - w) * a.at(tau) + w * b.values.col(j * m + k);
    }
  }
  g.period = (1.0 - w) * a.period + w * b.period;
  g.unfolding = 0.0;
  g.parameter = (1.0 - w) * a.parameter + w * b.parameter;
  return g;
}

double test_function(FloquetPointType type, const FloquetMultipliers& m, int pair) {
  const double t = m.traces[static_cast<std::size_t>(pair)];
  return type == FloquetPointType::kBranchPoint ? t - 2.0 : t + 2.0;
}

}  // namespace

std::string to_string(FloquetPointType type) {
  switch (type) {
    case FloquetPointType::kBranchPoint:
      return "branch_point";
    case FloquetPointType::kPeriodDoubling:
      return "period_doubling";
    case FloquetPointType::kFold:
      return "fold";
  }
  return "unknown";
}

namespace {

// Pairs with |lambda| at least this are far from the trivial pair's Jordan block at 1 (whose
// eigenvalues split by the square root of M's error).
constexpr double kSeparatedModulus = 2.0;

// The multipliers of the monodromy `monodromy` at x (on the orbit), reduced on the section
// normal . dx = 0 at fixed energy.
FloquetMultipliers multipliers_at(const PeriodicOrbitProblem& problem, const VectorXd& x0,
                                  const VectorXd& normal, const MatrixXd& monodromy) {
  const int n = problem.dimension;
  if (monodromy.rows() != n || monodromy.cols() != n) {
    throw std::invalid_argument("floquet_multipliers: the monodromy is " +
                                format_number(static_cast<int>(monodromy.rows())) + " x " +
                                format_number(static_cast<int>(monodromy.cols())) +
                                ", the problem's dimension " + format_number(n));
  }
  FloquetMultipliers out;
  const Eigen::VectorXcd all = monodromy.eigenvalues();
  for (Eigen::Index k = 0; k < all.size(); ++k) out.all.push_back(all[k]);
  std::sort(out.all.begin(), out.all.end(),
            [](const auto& a, const auto& b) { return std::abs(a) > std::abs(b); });

  VectorXd f(n), grad(n);
  problem.field(x0, &f, nullptr);
  problem.integral(x0, &grad);
  const double crossing = normal.dot(f);
  if (!(std::abs(crossing) > 0.0) || !std::isfinite(crossing)) {
    throw std::invalid_argument("floquet_multipliers: the orbit crosses the section with n . f = " +
                                format_number(crossing) + ", expected a transversal crossing");
  }
  // The tangent space of the section at fixed energy, and the reduced return map on it.
  MatrixXd constraints(2, n);
  constraints.row(0) = normal.transpose() / normal.norm();
  constraints.row(1) = grad.transpose() / std::max(grad.norm(), 1e-300);
  const Eigen::JacobiSVD<MatrixXd> svd(constraints, Eigen::ComputeFullV);
  const MatrixXd basis = svd.matrixV().rightCols(n - 2);
  const MatrixXd projector = MatrixXd::Identity(n, n) - f * normal.transpose() / crossing;
  const MatrixXd reduced = basis.transpose() * projector * monodromy * basis;
  const Eigen::VectorXcd eig = reduced.eigenvalues();
  std::vector<std::complex<double>> rest(eig.data(), eig.data() + eig.size());
  while (rest.size() >= 2) {
    const auto largest =
        std::max_element(rest.begin(), rest.end(),
                         [](const auto& a, const auto& b) { return std::abs(a) < std::abs(b); });
    const std::complex<double> lambda = *largest;
    rest.erase(largest);
    const std::complex<double> inverse = 1.0 / lambda;
    const auto partner =
        std::min_element(rest.begin(), rest.end(), [inverse](const auto& a, const auto& b) {
          return std::abs(a - inverse) < std::abs(b - inverse);
        });
    out.pairs.emplace_back(lambda, *partner);
    rest.erase(partner);
  }
  // A pair far off the unit circle is a simple, well-conditioned pair of eigenvalues of M
  // itself; the reduced map's are not as accurate for a small orbit, whose f and grad I carry
  // the round-off of z* + x relative to |x| (the projector's error times |M| ~ lambda_u). Take
  // M's eigenvalues nearest to them (the pairing and the order stay the reduced map's).
  const auto nearest = [&out](std::complex<double> z) {
    return *std::min_element(out.all.begin(), out.all.end(), [z](const auto& a, const auto& b) {
      return std::abs(a - z) < std::abs(b - z);
    });
  };
  for (auto& [a, b] : out.pairs) {
    if (std::abs(a) >= kSeparatedModulus) {
      a = nearest(a);
      b = nearest(b);
    }
  }
  std::sort(out.pairs.begin(), out.pairs.end(), [](const auto& a, const auto& b) {
    return (a.first + a.second).real() > (b.first + b.second).real();
  });
  for (const auto& [a, b] : out.pairs) out.traces.push_back((a + b).real());
  // The trivial pair: the multiplier of the flow direction (first order in the monodromy's
  // error, where the Jordan block's eigenvalues split by its square root), and the one that
  // the product of all eigenvalues leaves (det M, more accurately than an LU determinant of a
  // non-normal M).
  std::complex<double> pairs = 1.0, all_product = 1.0;
  for (const auto& [a, b] : out.pairs) pairs *= a * b;
  for (const auto& z : out.all) all_product *= z;
  const double along_flow = f.dot(monodromy * f) / f.squaredNorm();
  out.trivial = {along_flow, (all_product / (along_flow * pairs)).real()};
  out.error = std::max(std::abs(out.trivial.first - 1.0), std::abs(out.trivial.second - 1.0));
  for (const auto& [a, b] : out.pairs) out.error = std::max(out.error, std::abs(a * b - 1.0));
  if (!std::isfinite(out.error)) out.error = INFINITY;
  return out;
}

}  // namespace

FloquetMultipliers floquet_multipliers(const PeriodicOrbitProblem& problem,
                                       const PeriodicOrbitSolution& orbit,
                                       const MatrixXd& monodromy) {
  return multipliers_at(problem, orbit.initial_state(), problem.section_normal, monodromy);
}

FloquetMultipliers floquet_multipliers(const PeriodicOrbitProblem& problem,
                                       const OrbitMonodromy& monodromy) {
  if (monodromy.state.size() != problem.dimension) {
    throw std::invalid_argument("floquet_multipliers: the base point has size " +
                                format_number(static_cast<int>(monodromy.state.size())) +
                                ", the problem's dimension " + format_number(problem.dimension));
  }
  // The section through the base point perpendicular to the flow (transversal wherever f != 0).
  VectorXd f(problem.dimension);
  problem.field(monodromy.state, &f, nullptr);
  return multipliers_at(problem, monodromy.state, f, monodromy.matrix);
}

bool FloquetBifurcationOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!collocation.IsValid(error)) return false;
  if (!(parameter_tolerance > 0.0) || !std::isfinite(parameter_tolerance)) {
    return fail("parameter_tolerance = " + format_number(parameter_tolerance) +
                " must be positive and finite");
  }
  if (max_iterations < 1) {
    return fail("max_iterations = " + format_number(max_iterations) + " must be >= 1");
  }
  return true;
}

std::vector<FloquetMultipliers> orbit_multipliers(
    const PeriodicOrbitProblem& problem, const std::vector<PeriodicOrbitSolution>& orbits) {
  std::vector<FloquetMultipliers> multipliers;
  multipliers.reserve(orbits.size());
  for (const PeriodicOrbitSolution& o : orbits) {
    multipliers.push_back(floquet_multipliers(problem, orbit_monodromy(problem, o)));
  }
  return multipliers;
}

std::vector<FloquetSpecialPoint> floquet_special_points(const PeriodicOrbitProblem& problem,
                                                        const PeriodicFamily& family,
                                                        const FloquetBifurcationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("floquet_special_points: " + error);
  return floquet_special_points(problem, family, orbit_multipliers(problem, family.orbits),
                                options);
}

std::vector<FloquetSpecialPoint> floquet_special_points(
    const PeriodicOrbitProblem& problem, const PeriodicFamily& family,
    const std::vector<FloquetMultipliers>& multipliers, const FloquetBifurcationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("floquet_special_points: " + error);
  const std::vector<PeriodicOrbitSolution>& orbits = family.orbits;
  if (multipliers.size() != orbits.size()) {
    throw std::invalid_argument(
        "floquet_special_points: " + format_number(static_cast<int>(multipliers.size())) +
        " multipliers for " + format_number(static_cast<int>(orbits.size())) + " orbits");
  }
  std::vector<FloquetSpecialPoint> points;
  for (std::size_t i = 1; i < orbits.size(); ++i) {
    const PeriodicOrbitSolution& a = orbits[i - 1];
    const PeriodicOrbitSolution& b = orbits[i];
    std::vector<FloquetSpecialPoint> here;
    const int pairs =
        static_cast<int>(std::min(multipliers[i - 1].traces.size(), multipliers[i].traces.size()));
    for (const FloquetPointType type :
         {FloquetPointType::kBranchPoint, FloquetPointType::kPeriodDoubling}) {
      if (type == FloquetPointType::kBranchPoint && !options.branch_points) continue;
      if (type == FloquetPointType::kPeriodDoubling && !options.period_doublings) continue;
      for (int k = 0; k < pairs; ++k) {
        const double fa = test_function(type, multipliers[i - 1], k);
        const double fb = test_function(type, multipliers[i], k);
        if (!(fa * fb < 0.0)) continue;
        FloquetSpecialPoint p;
        p.type = type;
        p.index = static_cast<int>(i);
        p.pair = k;
        // Each trial orbit corrected at its s from the interpolation of a and b; the best one
        // (smallest |test|) is kept.
        CollocationOptions collocation = options.collocation;
        collocation.intervals = b.intervals();
        collocation.degree = b.degree;
        struct Trial {
          double value = INFINITY;
          PeriodicOrbitSolution orbit;
          MatrixXd monodromy;
          FloquetMultipliers multipliers;
        };
        std::optional<Trial> best;
        std::string failure;
        auto g = [&](double s) {
          const double w = (s - a.parameter) / (b.parameter - a.parameter);
          const PeriodicOrbitCorrection c =
              correct_periodic_orbit(problem, interpolated(a, b, w), s, collocation);
          if (!c.converged()) {
            failure = "the orbit at s = " + format_number(s) + ": " + to_string(c.stop) + ", " +
                      c.message;
            return static_cast<double>(NAN);
          }
          Trial t;
          t.orbit = c.orbit;
          const OrbitMonodromy m = orbit_monodromy(problem, c.orbit);
          t.monodromy = m.matrix;
          t.multipliers = floquet_multipliers(problem, m);
          t.value = test_function(type, t.multipliers, k);
          if (!best || std::abs(t.value) < std::abs(best->value)) best = t;
          return t.value;
        };
        RootOptions root;
        root.absolute_tolerance = options.parameter_tolerance;
        root.max_iterations = options.max_iterations;
        const RootSummary r = find_root(g, a.parameter, b.parameter, fa, fb, root);
        p.location = r.stop;
        p.location_iterations = r.iterations;
        if (!best) {
          // No trial orbit: the end with the smaller |test|.
          const bool first = std::abs(fa) < std::abs(fb);
          p.orbit = first ? a : b;
          p.monodromy = orbit_monodromy(problem, p.orbit).matrix;
          p.multipliers = first ? multipliers[i - 1] : multipliers[i];
          p.test_value = first ? fa : fb;
        } else {
          p.orbit = best->orbit;
          p.monodromy = best->monodromy;
          p.multipliers = best->multipliers;
          p.test_value = best->value;
        }
        p.message = to_string(type) + " of pair " + format_number(k) +
                    " at s = " + format_number(p.orbit.parameter) + ", " + to_string(r.stop) +
                    " in " + format_number(r.iterations) + " iterations";
        if (!r.converged() && !failure.empty()) p.message += " (" + failure + ")";
        here.push_back(std::move(p));
      }
    }
    if (options.folds && std::find(family.folds.begin(), family.folds.end(), static_cast<int>(i)) !=
                             family.folds.end()) {
      FloquetSpecialPoint p;
      p.type = FloquetPointType::kFold;
      p.index = static_cast<int>(i);
      p.orbit = b;
      p.monodromy = orbit_monodromy(problem, b).matrix;
      p.multipliers = multipliers[i];
      p.message = "s turned back at s = " + format_number(b.parameter);
      here.push_back(std::move(p));
    }
    // In the order of the family between a and b.
    std::sort(here.begin(), here.end(), [&](const auto& x, const auto& y) {
      return std::abs(x.orbit.parameter - a.parameter) < std::abs(y.orbit.parameter - a.parameter);
    });
    for (auto& p : here) points.push_back(std::move(p));
  }
  return points;
}

BranchDirection symmetry_breaking_direction(const PeriodicOrbitProblem& problem,
                                            const PeriodicOrbitSolution& orbit,
                                            const VectorXd& reflection) {
  const int n = problem.dimension;
  if (reflection.size() != n) {
    throw std::invalid_argument("symmetry_breaking_direction: the reflection has size " +
                                format_number(static_cast<int>(reflection.size())) + ", expected " +
                                format_number(n));
  }
  std::vector<int> odd;
  for (int i = 0; i < n; ++i) {
    if (reflection[i] == -1.0) {
      odd.push_back(i);
    } else if (reflection[i] != 1.0) {
      throw std::invalid_argument("symmetry_breaking_direction: reflection entry " +
                                  format_number(i) + " is " + format_number(reflection[i]) +
                                  ", expected +1 or -1");
    }
  }
  if (odd.empty()) {
    throw std::invalid_argument("symmetry_breaking_direction: the reflection has no -1 entry");
  }
  BranchDirection out;
  const MatrixXd m = collocation_monodromy(problem, orbit);
  const MatrixXd r = reflection.asDiagonal();
  out.commutator = (r * m * r - m).cwiseAbs().maxCoeff() / std::max(1.0, m.cwiseAbs().maxCoeff());
  const int k = static_cast<int>(odd.size());
  MatrixXd block(k, k);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) block(i, j) = m(odd[i], odd[j]);
  }
  block -= MatrixXd::Identity(k, k);
  const Eigen::JacobiSVD<MatrixXd> svd(block, Eigen::ComputeFullV);
  const VectorXd null = svd.matrixV().col(k - 1);
  out.initial = VectorXd::Zero(n);
  for (int i = 0; i < k; ++i) out.initial[odd[i]] = null[i];
  Eigen::Index largest = 0;
  out.initial.cwiseAbs().maxCoeff(&largest);
  if (out.initial[largest] < 0.0) out.initial = -out.initial;
  out.residual = ((m - MatrixXd::Identity(n, n)) * out.initial).norm();
  out.orbit = orbit;
  out.orbit.values = collocation_variation(problem, orbit, out.initial);
  return out;
}

BranchSwitch switch_branch(const PeriodicOrbitProblem& problem,
                           const PeriodicOrbitSolution& branch_point, const VectorXd& reflection,
                           const BranchSwitchOptions& options) {
  std::string error;
  if (!options.continuation.IsValid(&error)) throw std::invalid_argument("switch_branch: " + error);
  if (!std::isfinite(options.amplitude) || options.amplitude == 0.0) {
    throw std::invalid_argument("switch_branch: amplitude = " + format_number(options.amplitude) +
                                " must be finite and non-zero");
  }
  BranchSwitch out;
  out.direction = symmetry_breaking_direction(problem, branch_point, reflection);
  if (!(out.direction.commutator <= options.symmetry_tolerance)) {
    throw std::invalid_argument(
        "switch_branch: the family is not symmetric under the reflection (max |R M R - M| = " +
        format_number(out.direction.commutator) + " relative, above " +
        format_number(options.symmetry_tolerance) + ")");
  }
  const PeriodicOrbitSolution& d = out.direction.orbit;
  out.first = correct_periodic_orbit_along(
      problem, branch_point, [&d](double tau) { return d.at(tau); }, options.amplitude,
      options.continuation.collocation);
  if (!out.first.converged()) {
    out.message = "the first orbit on the new branch: " + to_string(out.first.stop) + ", " +
                  out.first.message;
    return out;
  }
  out.branch = continue_periodic_family(problem, out.first.orbit, options.continuation);
  out.ok = out.branch.summary.stop == PeriodicFamilyStop::kTargetReached;
  out.message = out.branch.summary.BriefReport();
  return out;
}

}  // namespace escape
