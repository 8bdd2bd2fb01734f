#pragma once
// The planar circular restricted three-body problem in the rotating frame (Zhong & Ross,
// section 4.3 and appendix A.4), with optional linear drag. Primaries m1 = 1 - mu at
// (-mu, 0) and m2 = mu at (1 - mu, 0), unit angular velocity; canonical coordinates
// (x, y, p_x, p_y) with xdot = p_x + y, ydot = p_y - x, and
//   H = ((p_x + y)^2 + (p_y - x)^2) / 2 + U(x, y),
//   U = -(x^2 + y^2) / 2 - (1 - mu) / r1 - mu / r2 - mu (1 - mu) / 2.
// Drag with coefficient c_h (eq. inter-exter damping2):
//   internal (relative to the rotating frame, "nebular drag"):  Q = -c_h (xdot, ydot)
//                                                                 = -c_h (p_x + y, p_y - x);
//   external (relative to the inertial frame, "inertial drag"): Q = -c_h (xdot - y, ydot + x)
//                                                                 = -c_h (p_x, p_y).
// Internal drag leaves the equilibria where they are; external drag moves L1, L2, L3 off
// the x-axis (y_e < 0 for small c_h), which the equilibrium solver finds from the
// undamped location.
//
// Collisions: H is singular at the primaries. Any evaluation closer than
// kCollisionDistance to a primary throws escape::CollisionError (a std::domain_error)
// naming the primary and the state, rather than returning inf or NaN.

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "escape/core/parameters.hpp"
#include "escape/core/types.hpp"

namespace escape {

// A state at (or numerically at) a collision with a primary.
class CollisionError : public std::domain_error {
 public:
  using std::domain_error::domain_error;
};

enum class Pcr3bpDrag { kNone, kInternal, kExternal };

std::string to_string(Pcr3bpDrag drag);

// Mass parameters of the two systems the paper uses.
inline constexpr double kSunJupiterMu = 9.537e-4;
inline constexpr double kEarthMoonMu = 0.01215;

struct Pcr3bpParameters {
  double mu = kSunJupiterMu;  // mass parameter m2 / (m1 + m2), 0 < mu <= 1/2
  Pcr3bpDrag drag = Pcr3bpDrag::kNone;
  double c_h = 0.0;  // non-dimensional linear drag coefficient

  // Throws std::invalid_argument naming the bad value (mu outside (0, 1/2], c_h < 0, or
  // c_h > 0 with drag = none).
  void validate() const;

  // The specs include `preset = custom | sun-jupiter | earth-moon`: a named preset sets mu
  // (and rejects a conflicting explicit mu); custom takes mu as given.
  static std::vector<ParameterSpec> specs();
  static Pcr3bpParameters from(const ParameterValues& values);
};

namespace pcr3bp_detail {
template <class T>
double value_of(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return value_of(x.value());
  }
}
[[noreturn]] void throw_collision(int primary, double x, double y, double distance);
}  // namespace pcr3bp_detail

// Coefficients of the effective quadratic Hamiltonian at an equilibrium (x_e, y_e)
// (appendix A.4, eq. T: H2 in dissipative):
//   H2 = (p_x^2 + p_y^2)/2 + p_x y - p_y x - (b1 x^2 + 2 b2 x y + b3 y^2)/2,
//   b1 = -U_xx - 1,  b2 = -U_xy,  b3 = -U_yy - 1  at (x_e, y_e).
// Without drag (or with internal drag) the equilibria stay on the axis and
// (b1, b2, b3) = (2 mu_bar, 0, -mu_bar); external drag moves them and makes b2 != 0.
struct Pcr3bpQuadraticCoefficients {
  double b1 = 0.0, b2 = 0.0, b3 = 0.0;
};

class Pcr3bp {
 public:
  using Parameters = Pcr3bpParameters;

  // States closer than this to a primary (in units of the primaries' separation) are
  // collisions: 1/r and its first two derivatives stay finite well beyond it.
  static constexpr double kCollisionDistance = 1e-12;

  explicit Pcr3bp(const Pcr3bpParameters& parameters = {});

  const Pcr3bpParameters& parameters() const { return parameters_; }
  bool is_conservative() const {
    return parameters_.drag == Pcr3bpDrag::kNone || parameters_.c_h == 0.0;
  }

  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const T vx = p[0] + q[1];
    const T vy = p[1] - q[0];
    return 0.5 * (vx * vx + vy * vy) + potential(q);
  }

  // The effective potential U(x, y) (gravity plus centrifugal).
  template <class T>
  T potential(const Vector2T<T>& q) const {
    using std::sqrt;
    const double mu = parameters_.mu;
    const T x = q[0], y = q[1];
    const T dx1 = x + mu, dx2 = x - (1.0 - mu);
    const T r1_squared = dx1 * dx1 + y * y;
    const T r2_squared = dx2 * dx2 + y * y;
    check_collision(1, pcr3bp_detail::value_of(x), pcr3bp_detail::value_of(y),
                    pcr3bp_detail::value_of(r1_squared));
    check_collision(2, pcr3bp_detail::value_of(x), pcr3bp_detail::value_of(y),
                    pcr3bp_detail::value_of(r2_squared));
    const T r1 = sqrt(r1_squared), r2 = sqrt(r2_squared);
    return -0.5 * (x * x + y * y) - (1.0 - mu) / r1 - mu / r2 - 0.5 * mu * (1.0 - mu);
  }

  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const T c(-parameters_.c_h);
    switch (parameters_.drag) {
      case Pcr3bpDrag::kInternal:
        return Vector2T<T>(c * (p[0] + q[1]), c * (p[1] - q[0]));
      case Pcr3bpDrag::kExternal:
        return Vector2T<T>(c * p[0], c * p[1]);
      case Pcr3bpDrag::kNone:
        break;
    }
    return Vector2T<T>(T(0.0) * p[0], T(0.0) * p[1]);
  }

  // x-coordinate of the collinear Lagrange point L1 (between the primaries), L2 (beyond
  // m2) or L3 (beyond m1) of the undamped problem: the root of dU/dx (x, 0) = 0 in its
  // interval, found with Boost's bracketing TOMS 748 solver. which = 1, 2 or 3.
  static double collinear_point(double mu, int which);
  // The undamped equilibrium state (x_e, y_e, -y_e, x_e) of L1..L5 (which = 1..5).
  static State lagrange_point(double mu, int which);
  // mu_bar = mu |x_e - 1 + mu|^-3 + (1 - mu) |x_e + mu|^-3 at a collinear point x_e.
  static double mu_bar(double mu, double x_e);
  // b1, b2, b3 at the position (x_e, y_e) of an equilibrium, from the closed-form second
  // derivatives of U. Defined at any position off the primaries (the caller passes an
  // equilibrium); throws CollisionError within kCollisionDistance of a primary and
  // std::invalid_argument for a non-finite position or mu outside (0, 1/2].
  static Pcr3bpQuadraticCoefficients quadratic_coefficients(double mu, double x_e, double y_e);

 private:
  static void check_collision(int primary, double x, double y, double r_squared) {
    if (!(r_squared >= kCollisionDistance * kCollisionDistance)) {
      pcr3bp_detail::throw_collision(primary, x, y, std::sqrt(r_squared));
    }
  }

  Pcr3bpParameters parameters_;
};

}  // namespace escape
