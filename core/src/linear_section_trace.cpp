#include "escape/core/linear_section_trace.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/linear_geometry_inputs.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Sign of the velocity across the section that points towards the saddle.
double toward_saddle_sign(double displacement) {
  return displacement > 0.0 ? -1.0 : 1.0;
}

int degrees_of_freedom_of(const MatrixXd& hessian, const MatrixXd& A, const char* who) {
  if (hessian.rows() != hessian.cols() || hessian.rows() % 2 != 0 || hessian.rows() < 4 ||
      A.rows() != hessian.rows() || A.cols() != hessian.cols()) {
    throw std::invalid_argument(std::string(who) +
                                ": the Hessian and A must be square of one even size >= 4, got " +
                                format_number(static_cast<double>(hessian.rows())) + " and " +
                                format_number(static_cast<double>(A.rows())));
  }
  return static_cast<int>(hessian.rows() / 2);
}

std::vector<int> free_coordinates(int dof, int fixed) {
  std::vector<int> free;
  for (int j = 0; j < dof; ++j) {
    if (j != fixed) free.push_back(j);
  }
  for (int j = 0; j < dof; ++j) {
    if (j != fixed) free.push_back(dof + j);
  }
  return free;
}

void check_fixed(int dof, int fixed, const char* who) {
  if (fixed < 0 || fixed >= dof) {
    throw std::invalid_argument(std::string(who) + ": the fixed coordinate must be in [0, " +
                                format_number(dof) + "), got " + format_number(fixed));
  }
}

}  // namespace

VectorXd transit_functional(const SymplecticNormalForm& nf) {
  if (nf.damped.damped) return nf.damped.unstable_left;
  return nf.C_inverse.row(0).transpose();
}

bool section_cuts_transit(const VectorXd& functional, int fixed) {
  const int dof = static_cast<int>(functional.size() / 2);
  if (fixed < 0 || fixed >= dof) return false;
  return std::abs(functional[dof + fixed]) >= 1e-14 * functional.norm();
}

std::string section_not_cutting_transit(int fixed,
                                        const std::vector<std::string>& coordinate_names) {
  const int dof = static_cast<int>(coordinate_names.size() / 2);
  const bool named = !coordinate_names.empty() && fixed >= 0 && fixed < dof;
  std::string coordinate = "q";
  if (named) {
    coordinate = coordinate_names[static_cast<std::size_t>(fixed)];
  } else {
    coordinate += format_number(fixed + 1);  // appended: GCC 12 warns falsely on "q" + s
  }
  const std::string momentum = named ? coordinate_names[static_cast<std::size_t>(dof + fixed)]
                                     : "the momentum conjugate to it";
  return "a section in " + coordinate + " does not cut the transit boundary: the boundary does " +
         "not involve " + momentum +
         " (the momentum closed by the energy on that section; its transit functional has no "
         "component along it); use a section in a coordinate the transit involves, such as the "
         "neck's";
}

SectionTrace linear_section_trace(const MatrixXd& hessian, const MatrixXd& A,
                                  const VectorXd& functional, int fixed, double displacement,
                                  double energy, int samples) {
  const char* who = "linear_section_trace";
  const int dof = degrees_of_freedom_of(hessian, A, who);
  check_fixed(dof, fixed, who);
  if (functional.size() != 2 * dof) {
    throw std::invalid_argument(std::string(who) + ": the functional must have " +
                                format_number(2 * dof) + " entries, got " +
                                format_number(static_cast<double>(functional.size())));
  }
  require_energy_above_saddle(energy);
  if (!std::isfinite(displacement)) {
    throw std::invalid_argument(std::string(who) + ": the displacement must be finite, got " +
                                format_number(displacement));
  }
  require_sample_count(samples, "linear_section_trace: samples");
  SectionTrace t;
  t.fixed = fixed;
  t.closed = dof + fixed;
  t.free = free_coordinates(dof, fixed);
  const VectorXd& l = functional;
  const int j = t.closed;
  if (!section_cuts_transit(l, fixed)) {
    throw std::invalid_argument(std::string(who) + ": " + section_not_cutting_transit(fixed, {}));
  }
  const int n = 2 * dof, m = n - 2;
  t.offset = VectorXd::Zero(n);
  t.offset[fixed] = displacement;
  t.offset[j] = -l[fixed] * displacement / l[j];
  t.map = MatrixXd::Zero(n, m);
  for (int k = 0; k < m; ++k) {
    t.map(t.free[k], k) = 1.0;
    t.map(j, k) = -l[t.free[k]] / l[j];
  }
  const MatrixXd Q = t.map.transpose() * hessian * t.map;
  const VectorXd b = t.map.transpose() * hessian * t.offset;
  const double c0 = 0.5 * t.offset.dot(hessian * t.offset) - energy;
  const double least = c0 + energy - 0.5 * b.dot(Eigen::LDLT<MatrixXd>(Q).solve(b));
  require_energy_resolved(
      energy, least, quadratic_energy_roundoff(hessian, t.offset),
      "at displacement " + format_number(displacement) + " of coordinate " + format_number(fixed));
  std::optional<HyperEllipsoid> e;
  try {
    e = hyper_ellipsoid_from_quadratic(Q, b, c0);
  } catch (const std::domain_error& error) {
    throw std::invalid_argument(std::string(who) + ": " + error.what());
  }
  if (!e) {
    t.reason = "no transit through the section at energy " + format_number(energy) +
               " (the boundary does not reach it)";
    return t;
  }
  t.empty = false;
  t.ellipsoid = *e;
  // Everything the trace holds is finite, or the energy is out of the model's scale.
  require_finite_at_energy(t.ellipsoid.center, "the trace's center", energy);
  require_finite_at_energy(t.ellipsoid.semi_axes, "the trace's semi_axes", energy);
  require_finite_at_energy(t.ellipsoid.axes, "the trace's axes", energy);
  require_finite_at_energy(t.ellipsoid.shape, "the trace's shape", energy);
  require_finite_at_energy(t.ellipsoid.volume(), "the trace's volume", energy);
  int toward = 0;
  const double sign = toward_saddle_sign(displacement);
  for (const VectorXd& x : t.ellipsoid.sample(samples)) {
    require_finite_at_energy(x, "a point of the trace", energy);
    if (sign * (A * t.displacement(x))[fixed] > 0.0) ++toward;
  }
  t.toward_saddle_fraction = static_cast<double>(toward) / samples;
  return t;
}

std::vector<VectorXd> trace_points(const SectionTrace& trace, int count) {
  require_sample_count(count, "points");
  if (trace.empty) return {};
  return trace.ellipsoid.sample(count);
}

std::optional<VectorXd> close_linear_energy(const MatrixXd& hessian, const MatrixXd& A, int fixed,
                                            double displacement, const VectorXd& x, double energy) {
  const char* who = "close_linear_energy";
  const int dof = degrees_of_freedom_of(hessian, A, who);
  check_fixed(dof, fixed, who);
  const std::vector<int> free = free_coordinates(dof, fixed);
  if (x.size() != static_cast<Eigen::Index>(free.size())) {
    throw std::invalid_argument(
        std::string(who) + ": expected " + format_number(static_cast<double>(free.size())) +
        " free coordinates, got " + format_number(static_cast<double>(x.size())));
  }
  VectorXd d = VectorXd::Zero(2 * dof);
  d[fixed] = displacement;
  for (std::size_t k = 0; k < free.size(); ++k) d[free[k]] = x[static_cast<Eigen::Index>(k)];
  // H2(d + s e_j) = a s^2 + b s + c.
  const int j = dof + fixed;
  const double a = 0.5 * hessian(j, j);
  const double b = (hessian * d)[j];
  const double c = 0.5 * d.dot(hessian * d) - energy;
  if (!(a > 0.0)) {
    throw std::invalid_argument(std::string(who) + ": H2 is not convex in the closed momentum");
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return std::nullopt;
  const double root = std::sqrt(disc);
  const double sign = toward_saddle_sign(displacement);
  for (const double s : {(-b + root) / (2.0 * a), (-b - root) / (2.0 * a)}) {
    VectorXd dz = d;
    dz[j] = s;
    if (sign * (A * dz)[fixed] > 0.0) return dz;
  }
  return std::nullopt;
}

}  // namespace escape
