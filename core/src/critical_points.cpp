#include "escape/core/critical_points.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "escape/core/errors.hpp"
#include "escape/core/format.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/model_system.hpp"

namespace escape {
namespace {

using Complex = std::complex<double>;

std::array<Complex, 4> sorted_eigenvalues(const Matrix4& m) {
  Eigen::EigenSolver<Matrix4> solver(m, false);
  std::array<Complex, 4> ev;
  for (int i = 0; i < 4; ++i) ev[i] = solver.eigenvalues()[i];
  std::sort(ev.begin(), ev.end(), [](const Complex& a, const Complex& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return ev;
}

double spectral_scale(const std::array<Complex, 4>& ev) {
  double scale = 0.0;
  for (const Complex& e : ev) scale = std::max(scale, std::abs(e));
  return scale;
}

CriticalPointType classify(const std::array<Complex, 4>& ev, double tolerance) {
  const double scale = spectral_scale(ev);
  if (!(scale > 0.0)) return CriticalPointType::kDegenerate;
  const double tol = tolerance * scale;
  int real = 0, imaginary = 0, complex = 0;
  for (const Complex& e : ev) {
    const bool re_zero = std::abs(e.real()) <= tol;
    const bool im_zero = std::abs(e.imag()) <= tol;
    if (re_zero && im_zero) return CriticalPointType::kDegenerate;
    if (im_zero) {
      ++real;
    } else if (re_zero) {
      ++imaginary;
    } else {
      ++complex;
    }
  }
  if (real == 2 && imaginary == 2) return CriticalPointType::kSaddleCenter;
  if (imaginary == 4) return CriticalPointType::kCenterCenter;
  if (real == 4) return CriticalPointType::kSaddleSaddle;
  if (complex == 4) return CriticalPointType::kComplexSaddle;
  return CriticalPointType::kDegenerate;
}

DampedPointType classify_damped(const std::array<Complex, 4>& ev, bool conservative,
                                double tolerance, int* unstable_out) {
  const double tol = tolerance * spectral_scale(ev);
  int unstable = 0, neutral = 0;
  for (const Complex& e : ev) {
    if (e.real() > tol) {
      ++unstable;
    } else if (e.real() >= -tol) {
      ++neutral;
    }
  }
  if (unstable_out != nullptr) *unstable_out = unstable;
  if (conservative) return DampedPointType::kConservative;
  if (neutral > 0) return DampedPointType::kNonHyperbolic;
  switch (unstable) {
    case 0:
      return DampedPointType::kSink;
    case 1:
      return DampedPointType::kIndex1Saddle;
    case 2:
      return DampedPointType::kIndex2Saddle;
    case 3:
      return DampedPointType::kIndex3Saddle;
    default:
      return DampedPointType::kSource;
  }
}

// Newton on g(p) = dH/dp (q, p) = 0 at fixed q. False if it does not settle.
bool solve_momenta(const TwoDofSystem& system, State& z, int iterations) {
  for (int k = 0; k < iterations; ++k) {
    const State grad = system.hamiltonian_gradient(z);
    const Eigen::Vector2d g = grad.tail<2>();
    if (!g.allFinite()) return false;
    const Eigen::Matrix2d h = system.hamiltonian_hessian(z).bottomRightCorner<2, 2>();
    Eigen::FullPivLU<Eigen::Matrix2d> lu(h);
    if (!lu.isInvertible()) return false;
    const Eigen::Vector2d step = lu.solve(g);
    if (!step.allFinite()) return false;
    z.tail<2>() -= step;
    if (step.lpNorm<Eigen::Infinity>() <= 1e-14 * (1.0 + z.tail<2>().lpNorm<Eigen::Infinity>())) {
      return true;
    }
  }
  return system.hamiltonian_gradient(z).tail<2>().allFinite();
}

CriticalPoint describe(const TwoDofSystem& system, const State& z,
                       const CriticalPointOptions& options) {
  CriticalPoint point;
  point.state = z;
  point.energy = system.hamiltonian(z);
  point.residual = system.vector_field(z).cwiseAbs().maxCoeff();
  const TwoDofLinearization lin = linearize(system, z);
  point.eigenvalues_M = sorted_eigenvalues(lin.M);
  point.type = classify(point.eigenvalues_M, options.spectrum_tolerance);
  point.eigenvalues_A = sorted_eigenvalues(lin.A);
  const bool conservative = system.is_conservative() || lin.D.cwiseAbs().maxCoeff() == 0.0;
  point.damped_type = classify_damped(point.eigenvalues_A, conservative, options.spectrum_tolerance,
                                      &point.unstable_dimension_A);
  return point;
}

// Index of the point at the same position, or -1.
int find_same(const std::vector<CriticalPoint>& points, const State& z, double tolerance) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if ((points[i].state.head<2>() - z.head<2>()).lpNorm<Eigen::Infinity>() <= tolerance) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

void validate(const PositionBox& box, const CriticalPointOptions& options) {
  std::string error;
  if (!box.IsValid(&error)) {
    throw std::invalid_argument("critical_points: invalid box: " + error);
  }
  if (!options.IsValid(&error)) {
    throw std::invalid_argument("critical_points: invalid options: " + error);
  }
}

void sort_points(std::vector<CriticalPoint>& points) {
  std::sort(points.begin(), points.end(), [](const CriticalPoint& a, const CriticalPoint& b) {
    return a.state[0] != b.state[0] ? a.state[0] < b.state[0] : a.state[1] < b.state[1];
  });
}

}  // namespace

std::string to_string(CriticalPointType type) {
  switch (type) {
    case CriticalPointType::kSaddleCenter:
      return "saddle x center";
    case CriticalPointType::kCenterCenter:
      return "center x center";
    case CriticalPointType::kSaddleSaddle:
      return "saddle x saddle";
    case CriticalPointType::kComplexSaddle:
      return "complex saddle";
    case CriticalPointType::kDegenerate:
      return "degenerate";
  }
  return "unknown";
}

std::string to_string(DampedPointType type) {
  switch (type) {
    case DampedPointType::kConservative:
      return "conservative";
    case DampedPointType::kSink:
      return "sink";
    case DampedPointType::kIndex1Saddle:
      return "index-1 saddle";
    case DampedPointType::kIndex2Saddle:
      return "index-2 saddle";
    case DampedPointType::kIndex3Saddle:
      return "index-3 saddle";
    case DampedPointType::kSource:
      return "source";
    case DampedPointType::kNonHyperbolic:
      return "non-hyperbolic";
  }
  return "unknown";
}

CriticalPointType classify_hamiltonian_spectrum(const Matrix4& M, double tolerance) {
  return classify(sorted_eigenvalues(M), tolerance);
}

DampedPointType classify_damped_spectrum(const Matrix4& A, bool conservative, double tolerance) {
  return classify_damped(sorted_eigenvalues(A), conservative, tolerance, nullptr);
}

bool PositionBox::contains(const Eigen::Vector2d& q, double margin) const {
  return (q.array() >= lower.array() - margin).all() && (q.array() <= upper.array() + margin).all();
}

bool PositionBox::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!lower.allFinite() || !upper.allFinite()) return fail("the box bounds must be finite");
  if (!(lower.array() < upper.array()).all()) {
    std::ostringstream out;
    out << "lower bounds (" << lower.transpose() << ") must be below the upper bounds ("
        << upper.transpose() << ")";
    return fail(out.str());
  }
  return true;
}

bool CriticalPointOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (grid_points < 1) return fail("grid_points must be >= 1, got " + format_number(grid_points));
  if (momentum_iterations < 1) return fail("momentum_iterations must be >= 1");
  if (!(duplicate_tolerance > 0.0 && duplicate_tolerance < 1.0)) {
    return fail("duplicate_tolerance must be in (0, 1)");
  }
  if (!(spectrum_tolerance > 0.0 && spectrum_tolerance < 1.0)) {
    return fail("spectrum_tolerance must be in (0, 1)");
  }
  std::string why;
  if (!equilibrium.IsValid(&why)) return fail("equilibrium: " + why);
  return true;
}

std::string CriticalPointsSummary::BriefReport() const {
  std::ostringstream out;
  out.precision(3);
  out << "critical points: " << starts << " starts, " << converged << " converged, " << failed
      << " failed, " << outside_box << " left the box, " << from_named
      << " added from named guesses, " << seconds << " s";
  return out.str();
}

const CriticalPoint& CriticalPointsResult::named(const std::string& name) const {
  for (const auto& p : points) {
    if (p.name == name) return p;
  }
  std::string names;
  for (const auto& p : points) {
    if (!p.name.empty()) names += (names.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("no critical point named '" + name +
                              "'; named points: " + (names.empty() ? std::string("none") : names));
}

int CriticalPointsResult::count(CriticalPointType type) const {
  return static_cast<int>(
      std::count_if(points.begin(), points.end(), [&](const auto& p) { return p.type == type; }));
}

CriticalPointsResult critical_points(const TwoDofSystem& system, const PositionBox& box,
                                     const CriticalPointOptions& options) {
  validate(box, options);
  const auto start_time = std::chrono::steady_clock::now();
  CriticalPointsResult result;
  auto& summary = result.summary;
  const double same = options.duplicate_tolerance * box.diagonal();
  const double margin = 1e-9 * box.diagonal();
  const int n = options.grid_points;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      ++summary.starts;
      State z = State::Zero();
      z[0] = box.lower[0] + (i + 0.5) * (box.upper[0] - box.lower[0]) / n;
      z[1] = box.lower[1] + (j + 0.5) * (box.upper[1] - box.lower[1]) / n;
      try {
        if (!solve_momenta(system, z, options.momentum_iterations)) {
          ++summary.failed;
          continue;
        }
        z = solve_equilibrium(system, z, options.equilibrium).state;
      } catch (const std::exception&) {
        // Not converged, or a singular state (e.g. a collision) on the way.
        ++summary.failed;
        continue;
      }
      ++summary.converged;
      if (!box.contains(z.head<2>(), margin)) {
        ++summary.outside_box;
        continue;
      }
      const int k = find_same(result.points, z, same);
      if (k >= 0) {
        ++result.points[k].starts;
        continue;
      }
      CriticalPoint point = describe(system, z, options);
      point.starts = 1;
      result.points.push_back(std::move(point));
    }
  }
  sort_points(result.points);
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

CriticalPointsResult critical_points(const ModelEntry& model, const ParameterValues& values,
                                     const PositionBox& box, const CriticalPointOptions& options) {
  validate(box, options);
  const auto start_time = std::chrono::steady_clock::now();
  const auto system = model.make_two_dof_system(values);
  CriticalPointsResult result = critical_points(*system, box, options);
  const double same = options.duplicate_tolerance * box.diagonal();
  const double margin = 1e-9 * box.diagonal();
  for (const NamedEquilibrium& named : model.equilibria(values)) {
    State z;
    try {
      z = solve_equilibrium(*system, State(named.guess), options.equilibrium).state;
    } catch (const std::exception&) {
      continue;  // this named point does not exist for these parameters
    }
    if (!box.contains(z.head<2>(), margin)) continue;
    const int k = find_same(result.points, z, same);
    if (k >= 0) {
      if (result.points[k].name.empty()) result.points[k].name = named.name;
      continue;
    }
    CriticalPoint point = describe(*system, z, options);
    point.name = named.name;
    result.points.push_back(std::move(point));
    ++result.summary.from_named;
  }
  sort_points(result.points);
  result.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

}  // namespace escape
