#include "escape/continuation/periodic_orbit_family.hpp"

#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "escape/core/cancellation.hpp"
#include "escape/core/format.hpp"

namespace escape {
namespace {

using Clock = std::chrono::steady_clock;
using Eigen::MatrixXd;
using Eigen::VectorXd;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Gauss-Legendre points of degree m on [0, 1] (Newton on the Legendre polynomial).
std::vector<double> gauss_points(int m) {
  std::vector<double> points(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (m + 0.5));
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= m; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double dp = m * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    points[static_cast<std::size_t>(m - 1 - i)] = 0.5 * (1.0 + x);
  }
  return points;
}

// Lagrange basis of the m + 1 equally spaced nodes k / m on [0, 1]: values and derivatives
// at sigma.
void lagrange(int m, double sigma, double* value, double* derivative) {
  for (int k = 0; k <= m; ++k) {
    double v = 1.0, d = 0.0;
    const double xk = static_cast<double>(k) / m;
    for (int l = 0; l <= m; ++l) {
      if (l == k) continue;
      const double xl = static_cast<double>(l) / m;
      // d(v * (sigma - xl) / (xk - xl)) by the product rule.
      d = (d * (sigma - xl) + v) / (xk - xl);
      v = v * (sigma - xl) / (xk - xl);
    }
    value[k] = v;
    if (derivative != nullptr) derivative[k] = d;
  }
}

struct Basis {
  int m = 0;
  MatrixXd L;  // m x (m + 1): basis values at the Gauss points
  MatrixXd D;  // m x (m + 1): d/dsigma
  explicit Basis(int degree) : m(degree), L(degree, degree + 1), D(degree, degree + 1) {
    const std::vector<double> c = gauss_points(degree);
    std::vector<double> v(static_cast<std::size_t>(degree + 1)), d(v.size());
    for (int i = 0; i < degree; ++i) {
      lagrange(degree, c[static_cast<std::size_t>(i)], v.data(), d.data());
      for (int k = 0; k <= degree; ++k) {
        L(i, k) = v[static_cast<std::size_t>(k)];
        D(i, k) = d[static_cast<std::size_t>(k)];
      }
    }
  }
};

// Unknowns X = (node values, T, eps, s); the collocation rows, then phase, integral and the
// border row c . (X - reference) - step (pseudo-arclength, or s fixed).
struct Border {
  VectorXd coefficients;
  VectorXd reference;
  double step = 0.0;
};

class Collocation {
 public:
  Collocation(const PeriodicOrbitProblem& problem, const CollocationOptions& options, VectorXd mesh)
      : problem_(problem),
        options_(options),
        basis_(options.degree),
        mesh_(std::move(mesh)),
        n_(problem.dimension),
        m_(options.degree),
        intervals_(static_cast<int>(mesh_.size()) - 1),
        points_(intervals_ * m_),
        size_(points_ * n_ + 3) {}

  int size() const { return size_; }
  // A mesh of the same size: the Newton matrix keeps its pattern (and its analysis).
  void set_mesh(VectorXd mesh) { mesh_ = std::move(mesh); }
  int t_index() const { return points_ * n_; }
  int eps_index() const { return points_ * n_ + 1; }
  int s_index() const { return points_ * n_ + 2; }
  const VectorXd& mesh() const { return mesh_; }
  int node(int j, int k) const { return (j * m_ + k) % points_; }

  VectorXd pack(const PeriodicOrbitSolution& orbit) const {
    VectorXd x(size_);
    x.head(points_ * n_) = Eigen::Map<const VectorXd>(orbit.values.data(), points_ * n_);
    x[t_index()] = orbit.period;
    x[eps_index()] = orbit.unfolding;
    x[s_index()] = orbit.parameter;
    return x;
  }

  PeriodicOrbitSolution unpack(const VectorXd& x) const {
    PeriodicOrbitSolution orbit;
    orbit.mesh = mesh_;
    orbit.degree = m_;
    orbit.values = Eigen::Map<const MatrixXd>(x.data(), n_, points_);
    orbit.period = x[t_index()];
    orbit.unfolding = x[eps_index()];
    orbit.parameter = x[s_index()];
    return orbit;
  }

  // The orbit's size: max |x| over the nodes (the unit of the tolerances).
  double scale(const VectorXd& x) const {
    const double s = std::max(x.head(points_ * n_).cwiseAbs().maxCoeff(), options_.scale_floor);
    return s > 0.0 ? s : 1.0;
  }

  // Weights of the continuation's inner product (orbit L2 over tau, eps, s; T left out).
  VectorXd weights() const {
    VectorXd w = VectorXd::Zero(size_);
    for (int j = 0; j < intervals_; ++j) {
      const double d = (mesh_[j + 1] - mesh_[j]) / m_;
      for (int k = 0; k < m_; ++k) w.segment(node(j, k) * n_, n_).setConstant(d);
    }
    w[eps_index()] = 1.0;
    w[s_index()] = 1.0;
    return w;
  }

  // F(X) and its Jacobian; false (with the reason) when the field fails.
  // F(X) into *residual and, when with_jacobian, its Jacobian into the matrix that
  // factorize() uses; false (with the reason) when the field fails.
  bool evaluate(const VectorXd& x, const Border& border, VectorXd* residual, bool with_jacobian,
                std::string* failure) const {
    residual->setZero(size_);
    triplets_.clear();
    const double period = x[t_index()];
    const double eps = x[eps_index()];
    VectorXd p(n_), f(n_), g(n_), r(n_);
    MatrixXd a(n_, n_);
    for (int j = 0; j < intervals_; ++j) {
      const double delta = mesh_[j + 1] - mesh_[j];
      for (int i = 0; i < m_; ++i) {
        p.setZero();
        for (int k = 0; k <= m_; ++k) p += basis_.L(i, k) * x.segment(node(j, k) * n_, n_);
        if (!problem_.field(p, &f, with_jacobian ? &a : nullptr) || !f.allFinite() ||
            (with_jacobian && !a.allFinite())) {
          *failure = "the field cannot be evaluated on the orbit";
          return false;
        }
        problem_.integral(p, &g);
        const int row = (j * m_ + i) * n_;
        r.noalias() = -delta * period * (f + eps * g);
        for (int k = 0; k <= m_; ++k) {
          const int col = node(j, k) * n_;
          r += basis_.D(i, k) * x.segment(col, n_);
          if (!with_jacobian) continue;
          const double lk = basis_.L(i, k);
          for (int rr = 0; rr < n_; ++rr) {
            for (int c = 0; c < n_; ++c) {
              double v = -delta * period * lk * a(rr, c);
              if (rr == c) v += basis_.D(i, k);
              triplets_.emplace_back(row + rr, col + c, v);
            }
          }
        }
        residual->segment(row, n_) = r;
        if (!with_jacobian) continue;
        for (int rr = 0; rr < n_; ++rr) {
          triplets_.emplace_back(row + rr, t_index(), -delta * (f[rr] + eps * g[rr]));
          triplets_.emplace_back(row + rr, eps_index(), -delta * period * g[rr]);
        }
      }
    }
    // Phase and integral at x(0).
    const int phase = points_ * n_, energy = phase + 1, last = phase + 2;
    const VectorXd x0 = x.head(n_);
    (*residual)[phase] = problem_.section_normal.dot(x0) - problem_.section_offset;
    VectorXd grad(n_);
    const double s0 = problem_.integral(x0, &grad);
    (*residual)[energy] = s0 - x[s_index()];
    for (int c = 0; c < n_; ++c) {
      triplets_.emplace_back(phase, c, problem_.section_normal[c]);
      triplets_.emplace_back(energy, c, grad[c]);
    }
    triplets_.emplace_back(energy, s_index(), -1.0);
    (*residual)[last] = border.coefficients.dot(x - border.reference) - border.step;
    for (int c = 0; c < size_; ++c) triplets_.emplace_back(last, c, border.coefficients[c]);
    if (!residual->allFinite() || !std::isfinite(s0) || !grad.allFinite()) {
      *failure = "non-finite residual";
      return false;
    }
    if (!with_jacobian) return true;
    // The pattern is the same at every evaluation: it is built once, then the values are
    // scattered into it.
    if (position_.empty()) {
      std::vector<Eigen::Triplet<double>> numbered;
      numbered.reserve(triplets_.size());
      for (std::size_t k = 0; k < triplets_.size(); ++k) {
        numbered.emplace_back(triplets_[k].row(), triplets_[k].col(), static_cast<double>(k));
      }
      jacobian_.resize(size_, size_);
      jacobian_.setFromTriplets(numbered.begin(), numbered.end());
      position_.resize(triplets_.size());
      for (Eigen::Index k = 0; k < jacobian_.nonZeros(); ++k) {
        position_[static_cast<std::size_t>(jacobian_.valuePtr()[k])] = k;
      }
    }
    double* values = jacobian_.valuePtr();
    for (std::size_t k = 0; k < triplets_.size(); ++k) values[position_[k]] = triplets_[k].value();
    return true;
  }

  bool factorize() const {
    if (!analyzed_) {
      lu_.analyzePattern(jacobian_);
      analyzed_ = true;
    }
    lu_.factorize(jacobian_);
    return lu_.info() == Eigen::Success;
  }
  VectorXd solve(const VectorXd& rhs) const { return lu_.solve(rhs); }

  // Newton from x at the given border; *x is updated in place. The matrix is factored at the
  // first iterate and kept while the steps shrink fast (a chord iteration: a good predictor
  // makes it converge as fast as Newton for the price of one factorization per step), and
  // factored again when they do not.
  PeriodicOrbitStop newton(VectorXd* x, const Border& border, int* iterations, double* residual,
                           std::string* message) const {
    VectorXd f;
    double previous_step = INFINITY;
    bool refactor = true;
    int factorizations = 0;
    for (int it = 0; it < options_.max_iterations; ++it) {
      if (!evaluate(*x, border, &f, refactor, message)) return PeriodicOrbitStop::kEvaluationFailed;
      const double size = scale(*x);
      *residual = f.head(points_ * n_).cwiseAbs().maxCoeff() / size;
      if (refactor) {
        if (!factorize()) {
          *message = "the collocation matrix is singular";
          return PeriodicOrbitStop::kSingularJacobian;
        }
        ++factorizations;
        refactor = false;
      }
      const VectorXd dx = solve(-f);
      if (!dx.allFinite()) {
        *message = "non-finite Newton step";
        return PeriodicOrbitStop::kDiverged;
      }
      *x += dx;
      ++*iterations;
      const double step = std::max(dx.head(points_ * n_).cwiseAbs().maxCoeff() / size,
                                   std::abs(dx[t_index()]) / std::abs((*x)[t_index()]));
      if (!((*x)[t_index()] > 0.0)) {
        *message = "the period became " + format_number((*x)[t_index()]);
        return PeriodicOrbitStop::kDiverged;
      }
      if (step <= options_.step_tolerance && *residual <= options_.residual_tolerance) {
        return PeriodicOrbitStop::kConverged;
      }
      if (step <= options_.step_tolerance) {
        // The step is at round-off: the residual of the updated point decides.
        if (!evaluate(*x, border, &f, false, message)) return PeriodicOrbitStop::kEvaluationFailed;
        *residual = f.head(points_ * n_).cwiseAbs().maxCoeff() / scale(*x);
        if (*residual <= options_.residual_tolerance) return PeriodicOrbitStop::kConverged;
      }
      if (it >= 1 && step > 0.1 * previous_step) {
        if (factorizations >= 3 && step > 0.5 * previous_step) {
          *message = "Newton does not converge (relative step " + format_number(step) + ")";
          return PeriodicOrbitStop::kDiverged;
        }
        refactor = true;
      }
      previous_step = step;
    }
    *message = "no convergence in " + format_number(options_.max_iterations) + " iterations";
    return PeriodicOrbitStop::kMaxIterations;
  }

 private:
  const PeriodicOrbitProblem& problem_;
  const CollocationOptions& options_;
  Basis basis_;
  VectorXd mesh_;
  int n_, m_, intervals_, points_, size_;
  mutable std::vector<Eigen::Triplet<double>> triplets_;
  mutable Eigen::SparseMatrix<double> jacobian_;
  mutable std::vector<Eigen::Index> position_;
  mutable Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu_;
  mutable bool analyzed_ = false;
};

VectorXd uniform_mesh(int intervals) {
  return VectorXd::LinSpaced(intervals + 1, 0.0, 1.0);
}

// The node values of `orbit` (or any function of tau) on a new mesh.
MatrixXd resample(const std::function<VectorXd(double)>& x, int n, const VectorXd& mesh, int m) {
  const int intervals = static_cast<int>(mesh.size()) - 1;
  MatrixXd values(n, intervals * m);
  for (int j = 0; j < intervals; ++j) {
    for (int k = 0; k < m; ++k) {
      values.col(j * m + k) = x(mesh[j] + (mesh[j + 1] - mesh[j]) * k / m);
    }
  }
  return values;
}

// The mesh that equidistributes delta |x^(m+1)|^(1/(m+1)) for the orbit, or nullopt when the
// current one is within 20 % of it.
std::optional<VectorXd> adapted_mesh(const PeriodicOrbitSolution& orbit) {
  const int intervals = orbit.intervals(), m = orbit.degree;
  const Eigen::Index n = orbit.values.rows();
  const int points = intervals * m;
  // m-th derivative per interval: the m-th forward difference of the equally spaced nodes.
  std::vector<double> binomial(static_cast<std::size_t>(m + 1), 1.0);
  for (int k = 1; k <= m; ++k) {
    binomial[static_cast<std::size_t>(k)] =
        binomial[static_cast<std::size_t>(k - 1)] * (m - k + 1) / k;
  }
  MatrixXd derivative(n, intervals);
  for (int j = 0; j < intervals; ++j) {
    const double delta = orbit.mesh[j + 1] - orbit.mesh[j];
    VectorXd d = VectorXd::Zero(n);
    for (int k = 0; k <= m; ++k) {
      const double sign = ((m - k) % 2 == 0) ? 1.0 : -1.0;
      d += sign * binomial[static_cast<std::size_t>(k)] * orbit.values.col((j * m + k) % points);
    }
    derivative.col(j) = d * std::pow(m / delta, m);
  }
  // |x^(m+1)| at each mesh point (cyclic), then per interval.
  std::vector<double> at_point(static_cast<std::size_t>(intervals));
  for (int j = 0; j < intervals; ++j) {
    const int before = (j + intervals - 1) % intervals;
    const double width =
        0.5 * (orbit.mesh[j + 1] - orbit.mesh[j] + orbit.mesh[before + 1] - orbit.mesh[before]);
    at_point[static_cast<std::size_t>(j)] =
        (derivative.col(j) - derivative.col(before)).cwiseAbs().maxCoeff() / width;
  }
  std::vector<double> density(static_cast<std::size_t>(intervals));
  double total = 0.0, largest = 0.0, smallest = INFINITY;
  for (int j = 0; j < intervals; ++j) {
    const double q = 0.5 * (at_point[static_cast<std::size_t>(j)] +
                            at_point[static_cast<std::size_t>((j + 1) % intervals)]);
    density[static_cast<std::size_t>(j)] = std::pow(q, 1.0 / (m + 1));
  }
  const double mean = [&] {
    double s = 0.0;
    for (int j = 0; j < intervals; ++j) {
      s += density[static_cast<std::size_t>(j)] * (orbit.mesh[j + 1] - orbit.mesh[j]);
    }
    return s;
  }();
  if (!(mean > 0.0) || !std::isfinite(mean)) return std::nullopt;
  std::vector<double> cumulative(static_cast<std::size_t>(intervals + 1), 0.0);
  for (int j = 0; j < intervals; ++j) {
    // A floor keeps the intervals where the estimate vanishes from growing without bound.
    double& q = density[static_cast<std::size_t>(j)];
    q = std::max(q, 0.05 * mean);
    const double e = q * (orbit.mesh[j + 1] - orbit.mesh[j]);
    largest = std::max(largest, e);
    smallest = std::min(smallest, e);
    total += e;
    cumulative[static_cast<std::size_t>(j + 1)] = total;
  }
  if (largest <= 1.2 * total / intervals) return std::nullopt;
  VectorXd mesh(intervals + 1);
  mesh[0] = 0.0;
  mesh[intervals] = 1.0;
  int j = 0;
  for (int k = 1; k < intervals; ++k) {
    const double target = total * k / intervals;
    while (cumulative[static_cast<std::size_t>(j + 1)] < target) ++j;
    const double a = cumulative[static_cast<std::size_t>(j)];
    const double b = cumulative[static_cast<std::size_t>(j + 1)];
    mesh[k] = orbit.mesh[j] + (orbit.mesh[j + 1] - orbit.mesh[j]) * (target - a) / (b - a);
  }
  return mesh;
}

void check(const PeriodicOrbitProblem& problem, const CollocationOptions& options) {
  std::string error;
  if (!problem.IsValid(&error)) throw std::invalid_argument("periodic orbit: " + error);
  if (!options.IsValid(&error)) throw std::invalid_argument("periodic orbit: " + error);
}

Border fixed_parameter(int size, int s_index, double parameter) {
  Border b;
  b.coefficients = VectorXd::Zero(size);
  b.coefficients[s_index] = 1.0;
  b.reference = VectorXd::Zero(size);
  b.reference[s_index] = parameter;
  return b;
}

PeriodicOrbitCorrection correct_on(const Collocation& c, VectorXd x, double parameter) {
  PeriodicOrbitCorrection r;
  x[c.s_index()] = parameter;
  int iterations = 0;
  double residual = INFINITY;
  r.stop = c.newton(&x, fixed_parameter(c.size(), c.s_index(), parameter), &iterations, &residual,
                    &r.message);
  r.orbit = c.unpack(x);
  r.orbit.newton_iterations = iterations;
  r.orbit.residual = residual;
  return r;
}

}  // namespace

bool PeriodicOrbitProblem::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (dimension < 2) return fail("dimension = " + format_number(dimension) + " must be >= 2");
  if (!field || !integral) return fail("the problem needs a field and an integral");
  if (section_normal.size() != dimension || !section_normal.allFinite() ||
      !(section_normal.norm() > 0.0)) {
    return fail("section_normal must be a non-zero vector of size " + format_number(dimension));
  }
  if (!std::isfinite(section_offset)) return fail("section_offset must be finite");
  return true;
}

bool CollocationOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (intervals < 3 || intervals > kMaxIntervals) {
    return fail("intervals = " + format_number(intervals) + " must be in [3, " +
                format_number(kMaxIntervals) + "]");
  }
  if (degree < 1 || degree > 12) {
    return fail("degree = " + format_number(degree) + " must be in [1, 12]");
  }
  if (!(step_tolerance > 0.0) || !(residual_tolerance > 0.0)) {
    return fail("step_tolerance and residual_tolerance must be positive");
  }
  if (!(scale_floor >= 0.0) || !std::isfinite(scale_floor)) {
    return fail("scale_floor = " + format_number(scale_floor) + " must be >= 0 and finite");
  }
  if (max_iterations < 1) {
    return fail("max_iterations = " + format_number(max_iterations) + " must be >= 1");
  }
  return true;
}

bool PeriodicFamilyOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!collocation.IsValid(error)) return false;
  if (!std::isfinite(target)) return fail("target = " + format_number(target) + " must be finite");
  if (!(min_step > 0.0) || !(initial_step >= min_step) || !(max_step >= initial_step) ||
      !std::isfinite(max_step)) {
    return fail("steps must satisfy 0 < min_step (" + format_number(min_step) +
                ") <= initial_step (" + format_number(initial_step) + ") <= max_step (" +
                format_number(max_step) + ")");
  }
  if (!(step_growth >= 1.0) || !(step_shrink > 0.0 && step_shrink < 1.0)) {
    return fail("step_growth must be >= 1 and step_shrink in (0, 1)");
  }
  if (!(max_tangent_angle > 0.0)) return fail("max_tangent_angle must be positive");
  if (max_steps < 1 || max_steps > kMaxSteps) {
    return fail("max_steps = " + format_number(max_steps) + " must be in [1, " +
                format_number(kMaxSteps) + "]");
  }
  if (fast_iterations < 1) return fail("fast_iterations must be >= 1");
  return true;
}

std::string to_string(PeriodicOrbitStop stop) {
  switch (stop) {
    case PeriodicOrbitStop::kConverged:
      return "converged";
    case PeriodicOrbitStop::kMaxIterations:
      return "max iterations";
    case PeriodicOrbitStop::kDiverged:
      return "diverged";
    case PeriodicOrbitStop::kEvaluationFailed:
      return "evaluation failed";
    case PeriodicOrbitStop::kSingularJacobian:
      return "singular jacobian";
  }
  return "unknown";
}

std::string to_string(PeriodicFamilyStop stop) {
  switch (stop) {
    case PeriodicFamilyStop::kTargetReached:
      return "target reached";
    case PeriodicFamilyStop::kMaxSteps:
      return "max steps";
    case PeriodicFamilyStop::kStepSizeBelowMinimum:
      return "step size below minimum";
    case PeriodicFamilyStop::kStartFailed:
      return "start failed";
  }
  return "unknown";
}

std::string PeriodicFamilySummary::BriefReport() const {
  std::ostringstream out;
  out << "periodic family (collocation): " << to_string(stop) << " after " << steps << " steps ("
      << rejected_steps << " rejected), " << newton_iterations
      << " Newton iterations, max residual " << format_number(max_residual) << ", arclength "
      << format_number(arclength) << ", " << format_number(wall_seconds) << " s";
  if (!message.empty()) out << ": " << message;
  return out.str();
}

VectorXd PeriodicOrbitSolution::at(double tau) const {
  const int intervals = this->intervals();
  double t = tau - std::floor(tau);
  int j =
      static_cast<int>(std::upper_bound(mesh.data(), mesh.data() + mesh.size(), t) - mesh.data()) -
      1;
  j = std::clamp(j, 0, intervals - 1);
  const double sigma = (t - mesh[j]) / (mesh[j + 1] - mesh[j]);
  std::vector<double> v(static_cast<std::size_t>(degree + 1));
  lagrange(degree, sigma, v.data(), nullptr);
  VectorXd x = VectorXd::Zero(values.rows());
  const int points = intervals * degree;
  for (int k = 0; k <= degree; ++k) {
    x += v[static_cast<std::size_t>(k)] * values.col((j * degree + k) % points);
  }
  return x;
}

namespace {

// Each interval's transfer matrix (n m x n): the linearized solution at the interval's nodes
// 1 .. m from its value at node 0, from the condensed collocation equations.
std::vector<MatrixXd> transfer_matrices(const PeriodicOrbitProblem& problem,
                                        const PeriodicOrbitSolution& orbit, const char* what) {
  const int n = problem.dimension, m = orbit.degree, intervals = orbit.intervals();
  if (orbit.values.rows() != n) {
    throw std::invalid_argument(std::string(what) + ": the orbit has dimension " +
                                format_number(static_cast<int>(orbit.values.rows())) +
                                ", the problem " + format_number(n));
  }
  const Basis basis(m);
  const int points = intervals * m;
  std::vector<MatrixXd> transfers;
  transfers.reserve(static_cast<std::size_t>(intervals));
  VectorXd p(n), f(n);
  MatrixXd a(n, n);
  for (int j = 0; j < intervals; ++j) {
    const double delta = orbit.mesh[j + 1] - orbit.mesh[j];
    MatrixXd rest = MatrixXd::Zero(n * m, n * m);
    MatrixXd first = MatrixXd::Zero(n * m, n);
    for (int i = 0; i < m; ++i) {
      p.setZero();
      for (int k = 0; k <= m; ++k) p += basis.L(i, k) * orbit.values.col((j * m + k) % points);
      problem.field(p, &f, &a);
      for (int k = 0; k <= m; ++k) {
        MatrixXd block = -delta * orbit.period * basis.L(i, k) * a;
        block.diagonal().array() += basis.D(i, k);
        if (k == 0) {
          first.middleRows(i * n, n) = block;
        } else {
          rest.block(i * n, (k - 1) * n, n, n) = block;
        }
      }
    }
    transfers.push_back(-rest.partialPivLu().solve(first));
  }
  return transfers;
}

}  // namespace

MatrixXd collocation_monodromy(const PeriodicOrbitProblem& problem,
                               const PeriodicOrbitSolution& orbit) {
  const int n = problem.dimension;
  MatrixXd monodromy = MatrixXd::Identity(n, n);
  for (const MatrixXd& transfer : transfer_matrices(problem, orbit, "collocation_monodromy")) {
    monodromy = transfer.bottomRows(n) * monodromy;
  }
  return monodromy;
}

OrbitMonodromy orbit_monodromy(const PeriodicOrbitProblem& problem,
                               const PeriodicOrbitSolution& orbit) {
  const int n = problem.dimension, m = orbit.degree;
  const std::vector<MatrixXd> transfers = transfer_matrices(problem, orbit, "orbit_monodromy");
  const int intervals = static_cast<int>(transfers.size());
  // The monodromy at mesh point j is Phi(tau_j, 0) Phi(1, tau_j): prefix times suffix product,
  // accurate enough to compare sizes (O(N n^3) for all of them).
  std::vector<MatrixXd> suffix(static_cast<std::size_t>(intervals + 1));
  suffix[static_cast<std::size_t>(intervals)] = MatrixXd::Identity(n, n);
  for (int j = intervals - 1; j >= 0; --j) {
    suffix[static_cast<std::size_t>(j)] = suffix[static_cast<std::size_t>(j + 1)] *
                                          transfers[static_cast<std::size_t>(j)].bottomRows(n);
  }
  MatrixXd prefix = MatrixXd::Identity(n, n);
  OrbitMonodromy out;
  double smallest = INFINITY;
  for (int j = 0; j < intervals; ++j) {
    const MatrixXd at = prefix * suffix[static_cast<std::size_t>(j)];
    const double size = at.cwiseAbs().maxCoeff();
    if (size < smallest || j == 0) {
      smallest = size;
      out.mesh_point = j;
    }
    prefix = transfers[static_cast<std::size_t>(j)].bottomRows(n) * prefix;
  }
  out.tau = orbit.mesh[out.mesh_point];
  out.state = orbit.values.col(out.mesh_point * m);
  if (problem.transition) {
    MatrixXd transition;
    std::string failure;
    if (problem.transition(out.state, orbit.period, &transition, &failure) &&
        transition.rows() == n && transition.cols() == n && transition.allFinite()) {
      out.matrix = std::move(transition);
      out.from_flow = true;
      return out;
    }
    out.message = "the flow's variational equations failed (" +
                  (failure.empty() ? std::string("no finite n x n matrix") : failure) +
                  "), the collocation's transfer matrices were used";
  }
  // The cyclic product from the base point.
  out.matrix = MatrixXd::Identity(n, n);
  for (int k = 0; k < intervals; ++k) {
    out.matrix =
        transfers[static_cast<std::size_t>((out.mesh_point + k) % intervals)].bottomRows(n) *
        out.matrix;
  }
  return out;
}

MatrixXd collocation_variation(const PeriodicOrbitProblem& problem,
                               const PeriodicOrbitSolution& orbit, const VectorXd& v0) {
  const int n = problem.dimension, m = orbit.degree;
  const std::vector<MatrixXd> transfers =
      transfer_matrices(problem, orbit, "collocation_variation");
  if (v0.size() != n) {
    throw std::invalid_argument("collocation_variation: v0 has size " +
                                format_number(static_cast<int>(v0.size())) + ", expected " +
                                format_number(n));
  }
  MatrixXd values(n, orbit.intervals() * m);
  VectorXd v = v0;
  for (std::size_t j = 0; j < transfers.size(); ++j) {
    const int first = static_cast<int>(j) * m;
    values.col(first) = v;
    const VectorXd rest = transfers[j] * v;
    for (int k = 1; k < m; ++k) values.col(first + k) = rest.segment((k - 1) * n, n);
    v = rest.tail(n);
  }
  return values;
}

PeriodicOrbitCorrection correct_periodic_orbit(const PeriodicOrbitProblem& problem,
                                               const std::function<VectorXd(double)>& guess,
                                               double period, double parameter,
                                               const CollocationOptions& options) {
  check(problem, options);
  if (!(period > 0.0) || !std::isfinite(parameter)) {
    throw std::invalid_argument("correct_periodic_orbit: period = " + format_number(period) +
                                " must be positive, parameter finite");
  }
  PeriodicOrbitSolution start;
  start.mesh = uniform_mesh(options.intervals);
  start.degree = options.degree;
  start.values = resample(guess, problem.dimension, start.mesh, options.degree);
  start.period = period;
  start.parameter = parameter;
  return correct_periodic_orbit(problem, start, parameter, options);
}

PeriodicOrbitCorrection correct_periodic_orbit(const PeriodicOrbitProblem& problem,
                                               const PeriodicOrbitSolution& guess, double parameter,
                                               const CollocationOptions& options) {
  check(problem, options);
  PeriodicOrbitSolution start = guess;
  if (guess.degree != options.degree || guess.intervals() != options.intervals) {
    start.mesh = uniform_mesh(options.intervals);
    start.degree = options.degree;
    start.values = resample([&guess](double tau) { return guess.at(tau); }, problem.dimension,
                            start.mesh, options.degree);
  }
  const Collocation c(problem, options, start.mesh);
  return correct_on(c, c.pack(start), parameter);
}

PeriodicOrbitCorrection correct_periodic_orbit_along(
    const PeriodicOrbitProblem& problem, const PeriodicOrbitSolution& reference,
    const std::function<VectorXd(double)>& direction, double amplitude,
    const CollocationOptions& options) {
  check(problem, options);
  if (!direction || !std::isfinite(amplitude) || amplitude == 0.0) {
    throw std::invalid_argument(
        "correct_periodic_orbit_along: amplitude = " + format_number(amplitude) +
        " must be finite and non-zero, with a direction");
  }
  PeriodicOrbitSolution start = reference;
  if (reference.degree != options.degree || reference.intervals() != options.intervals) {
    start.mesh = uniform_mesh(options.intervals);
    start.degree = options.degree;
    start.values = resample([&reference](double tau) { return reference.at(tau); },
                            problem.dimension, start.mesh, options.degree);
  }
  const Collocation c(problem, options, start.mesh);
  PeriodicOrbitSolution d = start;
  d.values = resample(direction, problem.dimension, start.mesh, options.degree);
  d.period = 0.0;
  d.unfolding = 0.0;
  d.parameter = 0.0;
  VectorXd tangent = c.pack(d);
  const VectorXd weights = c.weights();
  const double norm = std::sqrt((weights.array() * tangent.array().square()).sum());
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw std::invalid_argument("correct_periodic_orbit_along: the direction has L2 norm " +
                                format_number(norm) + ", expected finite and positive");
  }
  tangent /= norm;
  Border border;
  border.coefficients = weights.cwiseProduct(tangent);
  border.reference = c.pack(start);
  border.step = amplitude;
  VectorXd x = border.reference + amplitude * tangent;
  PeriodicOrbitCorrection r;
  int iterations = 0;
  double residual = INFINITY;
  r.stop = c.newton(&x, border, &iterations, &residual, &r.message);
  r.orbit = c.unpack(x);
  r.orbit.newton_iterations = iterations;
  r.orbit.residual = residual;
  return r;
}

PeriodicFamily continue_periodic_family(const PeriodicOrbitProblem& problem,
                                        const PeriodicOrbitSolution& start,
                                        const PeriodicFamilyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("continue_periodic_family: " + error);
  check(problem, options.collocation);
  if (options.target == start.parameter) {
    throw std::invalid_argument("continue_periodic_family: the target equals the start's s = " +
                                format_number(start.parameter));
  }
  const auto clock = Clock::now();
  PeriodicFamily family;
  PeriodicFamilySummary& summary = family.summary;
  const double direction = options.target > start.parameter ? 1.0 : -1.0;
  std::vector<std::optional<PeriodicOrbitSolution>> reported(options.report_parameters.size());

  auto collocation = std::make_unique<Collocation>(problem, options.collocation, start.mesh);
  VectorXd x = collocation->pack(start);
  // The start, corrected at its own s (one iteration when it is converged already).
  {
    PeriodicOrbitCorrection first = correct_on(*collocation, x, start.parameter);
    summary.newton_iterations += first.orbit.newton_iterations;
    if (!first.converged()) {
      summary.stop = PeriodicFamilyStop::kStartFailed;
      summary.message = "the start orbit: " + to_string(first.stop) + ", " + first.message;
      summary.wall_seconds = seconds_since(clock);
      return family;
    }
    x = collocation->pack(first.orbit);
    family.orbits.push_back(first.orbit);
    summary.max_residual = first.orbit.residual;
  }
  for (std::size_t r = 0; r < reported.size(); ++r) {
    if (options.report_parameters[r] == start.parameter) reported[r] = family.orbits.front();
  }
  // The first tangent: the s-row bordered matrix at the start, t_s = direction.
  VectorXd weights = collocation->weights();
  auto weighted_norm = [&weights](const VectorXd& v) {
    return std::sqrt((weights.array() * v.array().square()).sum());
  };
  VectorXd tangent;
  {
    VectorXd f;
    std::string failure;
    const Border b = fixed_parameter(collocation->size(), collocation->s_index(), start.parameter);
    if (!collocation->evaluate(x, b, &f, true, &failure) || !collocation->factorize()) {
      summary.stop = PeriodicFamilyStop::kStartFailed;
      summary.message = "no tangent at the start: " + failure;
      summary.wall_seconds = seconds_since(clock);
      return family;
    }
    VectorXd e = VectorXd::Zero(collocation->size());
    e[collocation->size() - 1] = direction;
    tangent = collocation->solve(e);
    tangent /= weighted_norm(tangent);
  }

  double step = options.initial_step;
  summary.stop = PeriodicFamilyStop::kMaxSteps;
  // The orbits at the requested parameters and at the target between the accepted points a
  // and b, corrected from the linear interpolation: false when one of them fails (the step is
  // then retried shorter, where the interpolation is closer). Committed only when all converge.
  struct Pending {
    std::vector<std::pair<std::size_t, PeriodicOrbitSolution>> reports;
    std::optional<PeriodicOrbitSolution> target;
  };
  auto between = [&](const VectorXd& a, const VectorXd& b, Pending* pending) {
    const int s = collocation->s_index();
    const double sa = a[s], sb = b[s];
    auto inside = [&](double v) { return (v - sa) * (v - sb) <= 0.0 && v != sa; };
    auto correct_at = [&](double v) -> std::optional<PeriodicOrbitSolution> {
      if (v == sb) return collocation->unpack(b);
      const double w = (v - sa) / (sb - sa);
      PeriodicOrbitCorrection c = correct_on(*collocation, (1.0 - w) * a + w * b, v);
      summary.newton_iterations += c.orbit.newton_iterations;
      if (!c.converged()) return std::nullopt;
      return c.orbit;
    };
    if (inside(options.target)) {
      pending->target = correct_at(options.target);
      if (!pending->target) return false;
    }
    for (std::size_t r = 0; r < reported.size(); ++r) {
      const double v = options.report_parameters[r];
      if (reported[r] || !inside(v)) continue;
      // Past the target the family is not followed.
      if (pending->target && (v - options.target) * direction > 0.0) continue;
      std::optional<PeriodicOrbitSolution> o =
          (pending->target && v == options.target) ? pending->target : correct_at(v);
      if (!o) return false;
      pending->reports.emplace_back(r, *o);
    }
    return true;
  };

  while (summary.steps < options.max_steps) {
    throw_if_cancelled();
    const VectorXd predicted = x + step * tangent;
    Border border;
    border.coefficients = weights.cwiseProduct(tangent);
    border.reference = x;
    border.step = step;
    VectorXd y = predicted;
    int iterations = 0;
    double residual = INFINITY;
    std::string message;
    const PeriodicOrbitStop stop =
        collocation->newton(&y, border, &iterations, &residual, &message);
    summary.newton_iterations += iterations;
    VectorXd next_tangent;
    bool accepted = stop == PeriodicOrbitStop::kConverged;
    if (accepted) {
      // Tangent at the new point: the matrix factored last, bordered by the old tangent.
      VectorXd e = VectorXd::Zero(collocation->size());
      e[collocation->size() - 1] = 1.0;
      next_tangent = collocation->solve(e);
      next_tangent /= weighted_norm(next_tangent);
      const double cosine = (weights.array() * next_tangent.array() * tangent.array()).sum();
      if (!(cosine >= std::cos(options.max_tangent_angle))) {
        accepted = false;
        message = "the tangent turned by " +
                  format_number(std::acos(std::clamp(cosine, -1.0, 1.0))) + " rad";
      }
    }
    if (!accepted) {
      ++summary.rejected_steps;
      step *= options.step_shrink;
      if (step < options.min_step) {
        summary.stop = PeriodicFamilyStop::kStepSizeBelowMinimum;
        summary.message = "step " + format_number(step) +
                          " below min_step at s = " + format_number(x[collocation->s_index()]) +
                          " (" + message + ")";
        break;
      }
      continue;
    }
    const int s = collocation->s_index();
    const bool fold = next_tangent[s] * tangent[s] < 0.0;
    Pending pending;
    if (!between(x, y, &pending)) {
      ++summary.rejected_steps;
      step *= options.step_shrink;
      if (step < options.min_step) {
        summary.stop = PeriodicFamilyStop::kStepSizeBelowMinimum;
        summary.message = "the orbits at the requested parameters did not converge";
        break;
      }
      continue;
    }
    for (auto& [r, o] : pending.reports) reported[r] = std::move(o);
    if (options.progress && !pending.reports.empty()) {
      const auto done = std::count_if(reported.begin(), reported.end(),
                                      [](const auto& o) { return o.has_value(); });
      options.progress(static_cast<int>(done), static_cast<int>(reported.size()));
    }
    if (fold) family.folds.push_back(static_cast<int>(family.orbits.size()));
    ++summary.steps;
    summary.arclength += step;
    if (pending.target) {
      summary.max_residual = std::max(summary.max_residual, pending.target->residual);
      family.orbits.push_back(*pending.target);
      summary.stop = PeriodicFamilyStop::kTargetReached;
      break;
    }
    PeriodicOrbitSolution orbit = collocation->unpack(y);
    orbit.newton_iterations = iterations;
    orbit.residual = residual;
    summary.max_residual = std::max(summary.max_residual, residual);
    family.orbits.push_back(orbit);
    x = y;
    tangent = next_tangent;
    if (iterations <= options.fast_iterations) {
      step = std::min(options.max_step, step * options.step_growth);
    } else if (iterations >= options.collocation.max_iterations - 2) {
      step = std::max(options.min_step, step * options.step_shrink);
    }
    if (options.collocation.adapt_mesh) {
      if (const std::optional<VectorXd> mesh = adapted_mesh(orbit)) {
        PeriodicOrbitSolution tangent_orbit = collocation->unpack(tangent);
        tangent_orbit.mesh = orbit.mesh;
        PeriodicOrbitSolution o = orbit, t = tangent_orbit;
        o.mesh = *mesh;
        o.values = resample([&orbit](double tau) { return orbit.at(tau); }, problem.dimension,
                            *mesh, orbit.degree);
        t.mesh = *mesh;
        t.values = resample([&tangent_orbit](double tau) { return tangent_orbit.at(tau); },
                            problem.dimension, *mesh, orbit.degree);
        collocation->set_mesh(*mesh);
        x = collocation->pack(o);
        tangent = collocation->pack(t);
        weights = collocation->weights();
        tangent /= weighted_norm(tangent);
      }
    }
  }
  if (summary.stop == PeriodicFamilyStop::kMaxSteps) {
    summary.message = "after " + format_number(options.max_steps) +
                      " steps at s = " + format_number(x[collocation->s_index()]);
  } else if (summary.stop == PeriodicFamilyStop::kTargetReached) {
    summary.message = "reached s = " + format_number(options.target);
  }
  for (auto& r : reported) {
    if (r) family.reported.push_back(*r);
  }
  summary.wall_seconds = seconds_since(clock);
  return family;
}

}  // namespace escape
