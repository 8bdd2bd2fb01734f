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

#include "escape/core/format.hpp"
#include "escape/core/register_model.hpp"
#include "escape/core/root_finding.hpp"

namespace escape {

// A state at (or numerically at) a collision with a primary.
class CollisionError : public std::domain_error {
 public:
  using std::domain_error::domain_error;
};

enum class Pcr3bpDrag { kNone, kInternal, kExternal };

inline std::string to_string(Pcr3bpDrag drag) {
  switch (drag) {
    case Pcr3bpDrag::kNone:
      return "none";
    case Pcr3bpDrag::kInternal:
      return "internal";
    case Pcr3bpDrag::kExternal:
      return "external";
  }
  return "unknown";
}

// Mass parameters of the two systems the paper uses.
inline constexpr double kSunJupiterMu = 9.537e-4;
inline constexpr double kEarthMoonMu = 0.01215;

struct Pcr3bpParameters {
  double mu = kSunJupiterMu;  // mass parameter m2 / (m1 + m2), 0 < mu <= 1/2
  Pcr3bpDrag drag = Pcr3bpDrag::kNone;
  double c_h = 0.0;  // non-dimensional linear drag coefficient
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
  static constexpr int degrees_of_freedom = 2;

  // States closer than this to a primary (in units of the primaries' separation) are
  // collisions: 1/r and its first two derivatives stay finite well beyond it.
  static constexpr double kCollisionDistance = 1e-12;
  // L1 and L2 lie about the Hill radius (mu / 3)^(1/3) from m2; below this they are not
  // resolved (they would fall within a few thousand collision distances of m2).
  static constexpr double kMinHillRadius = 1e3 * kCollisionDistance;

  // Throws std::invalid_argument naming the bad value (mu outside (0, 1/2], c_h < 0, or
  // c_h > 0 with drag = none).
  explicit Pcr3bp(const Pcr3bpParameters& parameters = {}) : parameters_(parameters) {
    validate_parameters<Pcr3bp>(parameters_);
    check_drag("pcr3bp", parameters_);
  }

  // The parameters include `preset = custom | sun-jupiter | earth-moon`: a named preset sets
  // mu (and rejects a conflicting explicit mu); custom takes mu as given.
  static ModelDescription<Pcr3bp> describe();

  // What the planar and the spatial problem (cr3bp.hpp) share: the parameter table, the
  // drag check (c_h > 0 needs drag internal or external) and the equilibrium guesses
  // (L1..L5 of the undamped problem, with a note on what external drag does to them).
  static void add_parameters(ParameterTable<Pcr3bpParameters>& table);
  static void check_drag(const std::string& model, const Pcr3bpParameters& p) {
    if (p.drag == Pcr3bpDrag::kNone && p.c_h != 0.0) {
      throw std::invalid_argument(
          model + ": c_h = " + format_number(p.c_h) +
          " was given with drag = none; choose drag = internal or external");
    }
  }
  static EquilibriumGuess lagrange_guess(const Pcr3bpParameters& p, int which);
  static std::string lagrange_description(int which, int degrees_of_freedom = 2);

  const Pcr3bpParameters& parameters() const { return parameters_; }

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
  // interval, found with the bracketing root finder (root_finding.hpp). which = 1, 2 or 3.
  static double collinear_point(double mu, int which);
  // Why L1 or L2 (which = 1, 2) cannot be computed for this mu (it is too small), or "".
  static std::string unresolved_collinear_point(double mu, int which);
  // The undamped equilibrium state (x_e, y_e, -y_e, x_e) of L1..L5 (which = 1..5).
  static State lagrange_point(double mu, int which);
  // mu_bar = mu |x_e - 1 + mu|^-3 + (1 - mu) |x_e + mu|^-3 at a collinear point x_e.
  static double mu_bar(double mu, double x_e) {
    return mu * std::pow(std::abs(x_e - 1.0 + mu), -3) +
           (1.0 - mu) * std::pow(std::abs(x_e + mu), -3);
  }
  // b1, b2, b3 at the position (x_e, y_e) of an equilibrium, from the closed-form second
  // derivatives of U. Defined at any position off the primaries (the caller passes an
  // equilibrium); throws CollisionError within kCollisionDistance of a primary and
  // std::invalid_argument for a non-finite position or mu outside (0, 1/2].
  static Pcr3bpQuadraticCoefficients quadratic_coefficients(double mu, double x_e, double y_e);

 private:
  static void check_mu(double mu) {
    if (!(mu > 0.0 && mu <= 0.5)) {
      throw std::invalid_argument("pcr3bp: mass parameter mu must be in (0, 1/2], got " +
                                  format_number(mu));
    }
  }
  static void check_collision(int primary, double x, double y, double r_squared) {
    if (!(r_squared >= kCollisionDistance * kCollisionDistance)) {
      throw_collision(primary, x, y, std::sqrt(r_squared));
    }
  }
  [[noreturn]] static void throw_collision(int primary, double x, double y, double distance) {
    throw CollisionError("pcr3bp: collision with primary m" + format_number(primary) +
                         " at (x, y) = (" + format_number(x) + ", " + format_number(y) +
                         "): distance " + format_number(distance) + " < " +
                         format_number(kCollisionDistance) + "; the Hamiltonian is singular there");
  }

  Pcr3bpParameters parameters_;
};

inline std::string Pcr3bp::unresolved_collinear_point(double mu, int which) {
  if (which != 1 && which != 2) return {};
  const double hill = std::cbrt(mu / 3.0);
  if (hill >= kMinHillRadius) return {};
  return "mu = " + format_number(mu) + " is too small for L" + format_number(which) +
         ": it would lie (mu / 3)^(1/3) = " + format_number(hill) +
         " from the primary m2, closer than " + format_number(kMinHillRadius) +
         ", where the model does not resolve it (collisions are at " +
         format_number(kCollisionDistance) +
         "); L1 and L2 need (mu / 3)^(1/3) >= " + format_number(kMinHillRadius) + ", mu >= 3e-27";
}

inline double Pcr3bp::collinear_point(double mu, int which) {
  check_mu(mu);
  if (const std::string why = unresolved_collinear_point(mu, which); !why.empty()) {
    throw std::invalid_argument("pcr3bp: " + why);
  }
  // On the x-axis, -dU/dx = x - (1 - mu)(x + mu)/r1^3 - mu (x - 1 + mu)/r2^3 has the
  // derivative 1 + 2 (1 - mu)/r1^3 + 2 mu/r2^3 > 0 and runs from -inf to +inf on each of
  // the three intervals separated by the primaries: exactly one root in each.
  // The brackets stop short of the primaries; next to m2 by less than the distance of L1 and
  // L2 from it, about (mu / 3)^(1/3).
  const double gap = 1e-9;
  const double gap_m2 = std::min(gap, 1e-3 * std::cbrt(mu / 3.0));
  double lo = 0.0, hi = 0.0;
  switch (which) {
    case 1:
      lo = -mu + gap;
      hi = 1.0 - mu - gap_m2;
      break;
    case 2:
      lo = 1.0 - mu + gap_m2;
      hi = 2.0;
      break;
    case 3:
      lo = -2.0;
      hi = -mu - gap;
      break;
    default:
      throw std::invalid_argument("pcr3bp: collinear points are L1, L2, L3 (1..3), got " +
                                  format_number(which));
  }
  // dU/dx on the x-axis.
  const auto axis_force = [mu](double x) {
    const double d1 = x + mu, d2 = x - 1.0 + mu;
    return -x + (1.0 - mu) * d1 / std::pow(std::abs(d1), 3) + mu * d2 / std::pow(std::abs(d2), 3);
  };
  RootOptions options;
  options.max_iterations = 200;
  const RootSummary s =
      find_root([&axis_force](double x) { return -axis_force(x); }, lo, hi, options);
  if (!s.converged()) {
    throw std::logic_error("pcr3bp: L" + format_number(which) + ": " + to_string(s.stop));
  }
  return 0.5 * (s.bracket.lower + s.bracket.upper);
}

inline State Pcr3bp::lagrange_point(double mu, int which) {
  double x = 0.0, y = 0.0;
  if (which >= 1 && which <= 3) {
    x = collinear_point(mu, which);
  } else if (which == 4 || which == 5) {
    x = 0.5 - mu;
    y = (which == 4 ? 1.0 : -1.0) * std::sqrt(3.0) / 2.0;
  } else {
    throw std::invalid_argument("pcr3bp: Lagrange points are L1..L5, got L" + format_number(which));
  }
  State z;
  z << x, y, -y, x;
  return z;
}

inline Pcr3bpQuadraticCoefficients Pcr3bp::quadratic_coefficients(double mu, double x_e,
                                                                  double y_e) {
  check_mu(mu);
  if (!std::isfinite(x_e) || !std::isfinite(y_e)) {
    throw std::invalid_argument("pcr3bp: quadratic_coefficients needs a finite position, got (" +
                                format_number(x_e) + ", " + format_number(y_e) + ")");
  }
  const double d1 = x_e + mu, d2 = x_e - 1.0 + mu;
  const double r1_squared = d1 * d1 + y_e * y_e, r2_squared = d2 * d2 + y_e * y_e;
  check_collision(1, x_e, y_e, r1_squared);
  check_collision(2, x_e, y_e, r2_squared);
  // U = -(x^2 + y^2)/2 - m1/r1 - m2/r2: U_ij = -delta_ij + sum_k m_k (delta_ij / r_k^3
  // - 3 d_ki d_kj / r_k^5), with d_k the offsets from primary k.
  const double r1 = std::sqrt(r1_squared), r2 = std::sqrt(r2_squared);
  const double a3 = (1.0 - mu) / (r1_squared * r1), b3 = mu / (r2_squared * r2);
  const double a5 = 3.0 * a3 / r1_squared, b5 = 3.0 * b3 / r2_squared;
  const double u_xx = -1.0 + a3 + b3 - a5 * d1 * d1 - b5 * d2 * d2;
  const double u_xy = -(a5 * d1 + b5 * d2) * y_e;
  const double u_yy = -1.0 + a3 + b3 - (a5 + b5) * y_e * y_e;
  return {-u_xx - 1.0, -u_xy, -u_yy - 1.0};
}

inline void Pcr3bp::add_parameters(ParameterTable<Pcr3bpParameters>& t) {
  t.real("mu", &Parameters::mu, "1",
         "mass parameter m2 / (m1 + m2), 0 < mu <= 1/2 (default Sun-Jupiter 9.537e-4)")
      .greater_than(0.0)
      .at_most(0.5);
  t.preset("preset",
           "custom: use mu as given; sun-jupiter (mu = 9.537e-4) or earth-moon (mu = 0.01215) set "
           "mu (an explicit different mu is rejected)",
           {{"custom", {}},
            {"sun-jupiter", {{"mu", kSunJupiterMu}}},
            {"earth-moon", {{"mu", kEarthMoonMu}}}});
  t.choice(
      "drag", &Parameters::drag,
      {{"none", Pcr3bpDrag::kNone},
       {"internal", Pcr3bpDrag::kInternal},
       {"external", Pcr3bpDrag::kExternal}},
      "none; internal: -c_h times the velocity in the rotating frame; external: -c_h times the "
      "inertial velocity (moves L1, L2, L3)");
  t.real("c_h", &Parameters::c_h, "1", "non-dimensional linear drag coefficient").at_least(0.0);
}

// The undamped location, with what external drag does to it: it moves L1..L3, and L3 and
// L4 move towards each other along the unit circle and vanish in a fold (c_h ~ 6.9e-4 for
// Sun-Jupiter, 8.8e-3 for Earth-Moon).
inline EquilibriumGuess Pcr3bp::lagrange_guess(const Pcr3bpParameters& p, int which) {
  if (const std::string why = unresolved_collinear_point(p.mu, which); !why.empty()) {
    return EquilibriumGuess::absent(why);
  }
  std::string note;
  if (p.drag == Pcr3bpDrag::kExternal && p.c_h > 0.0) {
    note = "the guess is the undamped location, external drag moves the equilibrium";
    if (which == 3 || which == 4) {
      note += "; it merges with L" + format_number(which == 3 ? 4 : 3) +
              " and disappears above a small c_h (docs/models/pcr3bp.md)";
    }
  }
  return EquilibriumGuess::at(lagrange_point(p.mu, which), note);
}

inline std::string Pcr3bp::lagrange_description(int which, int degrees_of_freedom) {
  const char* where[] = {"between the primaries", "beyond the smaller primary m2",
                         "beyond the larger primary m1"};
  if (which <= 3) {
    return std::string("collinear Lagrange point ") + where[which - 1] + " (index-1 saddle)";
  }
  return std::string("equilateral Lagrange point, y ") + (which == 4 ? "> 0" : "< 0") +
         (degrees_of_freedom == 2 ? " (center x center" : " (center x center x center") +
         " for mu below Routh's 0.0385)";
}

inline ModelDescription<Pcr3bp> Pcr3bp::describe() {
  ModelDescription<Pcr3bp> d(
      "pcr3bp",
      "planar circular restricted three-body problem in the rotating frame (mass parameter mu) "
      "with optional internal or external linear drag c_h");
  d.coordinates = {"x", "y", "px", "py"};
  add_parameters(d.parameters);
  d.singularity("the primary m1", [](const Pcr3bp& model) {
    return Eigen::VectorXd(Eigen::Vector2d(-model.parameters().mu, 0.0));
  });
  d.singularity("the primary m2", [](const Pcr3bp& model) {
    return Eigen::VectorXd(Eigen::Vector2d(1.0 - model.parameters().mu, 0.0));
  });
  for (int i = 1; i <= 5; ++i) {
    d.equilibrium("L" + format_number(i), lagrange_description(i),
                  [i](const Pcr3bp& model) { return lagrange_guess(model.parameters(), i); });
  }
  d.equilibrium_quantities({"b1", "b2", "b3"}, [](const Pcr3bp& model, const State& z) {
    const auto b = quadratic_coefficients(model.parameters().mu, z[0], z[1]);
    return std::vector<double>{b.b1, b.b2, b.b3};
  });
  return d;
}

}  // namespace escape

ESCAPE_REGISTER_MODEL(escape::Pcr3bp);
