#pragma once
// Snap-through of a shallow arch (buckled beam) with in-plane immovable ends: the two-mode
// Galerkin model of Zhong & Ross, section 3.2 and appendix A.1 (after Zhong, Virgin & Ross
// 2018). The transverse deflection and the stress-free initial shape are
//   w(x, t) = X(t) phi_1(x) + Y(t) phi_2(x),   w_0(x) = gamma_1 phi_1(x) + gamma_2 phi_2(x),
// with phi_1 the symmetric and phi_2 the antisymmetric buckling mode of the beam:
//   clamped-clamped:   phi_1 = 1 - cos(2 pi x / L),
//                      phi_2 = 1 - 2x/L - cos(k x) + 2 sin(k x) / (k L),  k L = 2 beta,
//                      beta = 4.4934... the first positive root of tan(beta) = beta;
//   simply supported:  phi_i = sin(i pi x / L).
// The Galerkin coefficients are computed by Gauss-Kronrod quadrature (Boost.Math):
//   (M_i, C_i) = (rho A, c_d) int phi_i^2,  K_i = E I int phi_i''^2,  G_i = int phi_i'^2,
// and the canonical coordinates are (X, Y, p_X = M_1 Xdot, p_Y = M_2 Ydot), with
//   H = p_X^2 / (2 M_1) + p_Y^2 / (2 M_2) + U(X, Y),
//   U = -K_1 gamma_1 X - K_2 gamma_2 Y + K_1 X^2/2 + K_2 Y^2/2 - N_T (G_1 X^2 + G_2 Y^2)/2
//       - e G_1^2 (gamma_1^2 X^2/2 - X^4/4) - e G_2^2 (gamma_2^2 Y^2/2 - Y^4/4)
//       - e G_1 G_2 (gamma_2^2 X^2 + gamma_1^2 Y^2 - X^2 Y^2)/2,   e = E A / (2 L),
// and the viscous damping Q = -C_H p with C_H = C_i / M_i = c_d / (rho A).
//
// Units: SI throughout (X, Y and the imperfections gamma_i are mode amplitudes in metres,
// since the mode shapes are dimensionless). See docs/models/arch.md for the landscape
// (wells W1, W2, saddles S1, S2, hilltop H) and where the default values come from.

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/equilibrium.hpp"
#include "escape/core/errors.hpp"
#include "escape/core/format.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/register_model.hpp"
#include "escape/core/root_finding.hpp"

namespace escape {

enum class ArchEnds { kClamped, kSimplySupported };

struct ArchParameters {
  ArchEnds ends = ArchEnds::kClamped;
  double E = 200e9;      // Young's modulus [Pa] (steel)
  double rho = 7850.0;   // mass density [kg/m^3] (steel)
  double L = 0.3;        // span [m]
  double b = 0.01;       // width of the rectangular cross-section [m]
  double d = 0.001;      // thickness of the cross-section [m]
  double N_T = 220.0;    // axial (thermal) compressive load [N]; about 3 times the first
                         // clamped-clamped Euler load 4 pi^2 E I / L^2 = 73.1 N
  double gamma_1 = 0.0;  // imperfection amplitude of the first mode [m]
  double gamma_2 = 0.0;  // imperfection amplitude of the second mode [m]
  double c_d = 0.0;      // linear viscous damping per unit length [N s/m^2]

  double area() const { return b * d; }
  double second_moment() const { return b * d * d * d / 12.0; }
};

inline std::string to_string(ArchEnds ends) {
  return ends == ArchEnds::kClamped ? "clamped" : "simply-supported";
}

// The Galerkin coefficients of eq. (Galerkin-coefficient) and the cross integrals that the
// two-mode reduction assumes to vanish (they do, by the symmetry of phi_1 and the
// antisymmetry of phi_2 about x = L/2; the constructor checks it).
struct ArchCoefficients {
  double M1 = 0, M2 = 0;  // rho A int phi_i^2 [kg]
  double C1 = 0, C2 = 0;  // c_d int phi_i^2 [N s/m]
  double K1 = 0, K2 = 0;  // E I int phi_i''^2 [N/m]
  double G1 = 0, G2 = 0;  // int phi_i'^2 [1/m]
  double e = 0;           // E A / (2 L) [N/m]
  double C_H = 0;         // C_i / M_i = c_d / (rho A) [1/s]
  // Cross integrals int phi_1 phi_2, int phi_1' phi_2', int phi_1'' phi_2'' (zero up to
  // quadrature error).
  double mass_cross = 0, geometric_cross = 0, stiffness_cross = 0;

  // Euler buckling load of mode i, P_i = K_i / G_i [N]: N_T > P_2 > P_1 is needed for the
  // five-point landscape of the symmetric arch.
  double P1() const { return K1 / G1; }
  double P2() const { return K2 / G2; }
};

// beta = 4.4934...: the first positive root of tan(beta) = beta, found once with the
// bracketing root finder (root_finding.hpp). The clamped-clamped phi_2 has wavenumber k = 2 beta /
// L.
inline double clamped_antisymmetric_root() {
  static const double root = [] {
    // tan(beta) = beta  <=>  sin(beta) - beta cos(beta) = 0, bracketed in (pi, 3 pi / 2).
    const RootSummary s =
        find_root([](double beta) { return std::sin(beta) - beta * std::cos(beta); },
                  std::numbers::pi + 0.1, 1.5 * std::numbers::pi - 1e-3);
    if (!s.converged()) throw std::logic_error("arch: tan(beta) = beta: " + to_string(s.stop));
    return 0.5 * (s.bracket.lower + s.bracket.upper);
  }();
  return root;
}

namespace arch_detail {

// Integral of f over [0, L]: 61-point Gauss-Kronrod, adaptive, to round-off.
template <class F>
double integrate(F f, double L) {
  return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(f, 0.0, L, 15, 1e-14);
}

inline double clamped_mode(int mode, int derivative, double x, double L) {
  using std::cos;
  using std::sin;
  if (mode == 1) {
    const double a = 2.0 * std::numbers::pi / L;
    const double c = cos(a * x), s = sin(a * x);
    switch (derivative) {
      case 0:
        return 1.0 - c;
      case 1:
        return a * s;
      case 2:
        return a * a * c;
      case 3:
        return -a * a * a * s;
      default:
        return -a * a * a * a * c;
    }
  }
  const double k = 2.0 * clamped_antisymmetric_root() / L;
  const double c = cos(k * x), s = sin(k * x);
  switch (derivative) {
    case 0:
      return 1.0 - 2.0 * x / L - c + 2.0 * s / (k * L);
    case 1:
      return -2.0 / L + k * s + 2.0 * c / L;
    case 2:
      return k * k * c - 2.0 * k * s / L;
    case 3:
      return -k * k * k * s - 2.0 * k * k * c / L;
    default:
      return -k * k * k * k * c + 2.0 * k * k * k * s / L;
  }
}

inline double simply_supported_mode(int mode, int derivative, double x, double L) {
  const double a = mode * std::numbers::pi / L;
  const double c = std::cos(a * x), s = std::sin(a * x);
  switch (derivative) {
    case 0:
      return s;
    case 1:
      return a * c;
    case 2:
      return -a * a * s;
    case 3:
      return -a * a * a * c;
    default:
      return a * a * a * a * s;
  }
}

}  // namespace arch_detail

// Mode shape phi_i (i = 1, 2) or its derivative of order 0..4 at x in [0, L].
inline double arch_mode_shape(ArchEnds ends, int mode, int derivative, double x, double L) {
  if (mode != 1 && mode != 2) {
    throw std::invalid_argument("arch_mode_shape: mode must be 1 or 2, got " + format_number(mode));
  }
  if (derivative < 0 || derivative > 4) {
    throw std::invalid_argument("arch_mode_shape: derivative must be 0..4, got " +
                                format_number(derivative));
  }
  return ends == ArchEnds::kClamped ? arch_detail::clamped_mode(mode, derivative, x, L)
                                    : arch_detail::simply_supported_mode(mode, derivative, x, L);
}

class ShallowArch;
ArchCoefficients arch_coefficients(const ArchParameters& parameters);

// A named equilibrium of the arch with its starting guess for the solver.
struct ArchEquilibrium {
  std::string name;  // W1, W2, S1, S2, H
  std::string description;
  State state = State::Zero();
};

class ShallowArch {
 public:
  using Parameters = ArchParameters;
  static constexpr int degrees_of_freedom = 2;

  // Throws std::invalid_argument naming the bad value.
  explicit ShallowArch(const ArchParameters& parameters = {})
      : parameters_(parameters), coefficients_(arch_coefficients(parameters)) {
    const auto& c = coefficients_;
    // The two-mode reduction (eq. odes) drops the cross integrals; they must vanish.
    const double tol = 1e-9;
    if (std::abs(c.mass_cross) >
            tol * std::sqrt(c.M1 * c.M2) / (parameters_.rho * parameters_.area()) ||
        std::abs(c.geometric_cross) > tol * std::sqrt(c.G1 * c.G2) ||
        std::abs(c.stiffness_cross) >
            tol * std::sqrt(c.K1 * c.K2) / (parameters_.E * parameters_.second_moment())) {
      throw std::logic_error("arch: the mode shapes are not orthogonal (cross integrals " +
                             format_number(c.mass_cross) + ", " + format_number(c.geometric_cross) +
                             ", " + format_number(c.stiffness_cross) + ")");
    }
  }

  static ModelDescription<ShallowArch> describe();

  const ArchParameters& parameters() const { return parameters_; }
  const ArchCoefficients& coefficients() const { return coefficients_; }

  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const auto& c = coefficients_;
    return p[0] * p[0] / (2.0 * c.M1) + p[1] * p[1] / (2.0 * c.M2) + potential(q);
  }

  template <class T>
  T potential(const Vector2T<T>& q) const {
    const auto& c = coefficients_;
    const double g1 = parameters_.gamma_1, g2 = parameters_.gamma_2, n = parameters_.N_T;
    const T X = q[0], Y = q[1];
    const T X2 = X * X, Y2 = Y * Y;
    return -c.K1 * g1 * X - c.K2 * g2 * Y + 0.5 * c.K1 * X2 + 0.5 * c.K2 * Y2 -
           0.5 * n * (c.G1 * X2 + c.G2 * Y2) -
           c.e * c.G1 * c.G1 * (0.5 * g1 * g1 * X2 - 0.25 * X2 * X2) -
           c.e * c.G2 * c.G2 * (0.5 * g2 * g2 * Y2 - 0.25 * Y2 * Y2) -
           0.5 * c.e * c.G1 * c.G2 * (g2 * g2 * X2 + g1 * g1 * Y2 - X2 * Y2);
  }

  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& /*q*/, const Vector2T<T>& p) const {
    return T(-coefficients_.C_H) * p;
  }

 private:
  ArchParameters parameters_;
  ArchCoefficients coefficients_;
};

inline ArchCoefficients arch_coefficients(const ArchParameters& p) {
  validate_parameters<ShallowArch>(p);
  const double L = p.L;
  auto phi = [&](int mode, int derivative) {
    return [&p, L, mode, derivative](double x) {
      return arch_mode_shape(p.ends, mode, derivative, x, L);
    };
  };
  auto product = [&](int m1, int d1, int m2, int d2) {
    const auto f1 = phi(m1, d1);
    const auto f2 = phi(m2, d2);
    return arch_detail::integrate([&](double x) { return f1(x) * f2(x); }, L);
  };
  ArchCoefficients c;
  const double mass1 = product(1, 0, 1, 0), mass2 = product(2, 0, 2, 0);
  c.M1 = p.rho * p.area() * mass1;
  c.M2 = p.rho * p.area() * mass2;
  c.C1 = p.c_d * mass1;
  c.C2 = p.c_d * mass2;
  c.K1 = p.E * p.second_moment() * product(1, 2, 1, 2);
  c.K2 = p.E * p.second_moment() * product(2, 2, 2, 2);
  c.G1 = product(1, 1, 1, 1);
  c.G2 = product(2, 1, 2, 1);
  c.e = p.E * p.area() / (2.0 * L);
  c.C_H = p.c_d / (p.rho * p.area());
  c.mass_cross = product(1, 0, 2, 0);
  c.geometric_cross = product(1, 1, 2, 1);
  c.stiffness_cross = product(1, 2, 2, 2);
  return c;
}

// The named equilibria of the arch, in order, with what they are.
inline const std::vector<std::pair<std::string, std::string>>& arch_equilibrium_names() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"W1", "well: the arch buckled in its first mode, X > 0"},
      {"W2", "well: the snapped-through (inverted) first-mode shape, X < 0"},
      {"S1", "index-1 saddle on the snap-through path, Y > 0"},
      {"S2", "index-1 saddle on the snap-through path, Y < 0"},
      {"H", "hilltop: the flat (unbuckled) configuration, unstable in both modes"}};
  return names;
}

// The equilibrium `name` of the symmetric arch (gamma = 0) in closed form:
//   H = (0, 0); W1, W2 = (+-X_w, 0), X_w^2 = (N_T - P_1) / (e G_1);
//   S1, S2 = (0, +-Y_s), Y_s^2 = (N_T - P_2) / (e G_2);
// absent, saying why, where N_T <= P_i. Throws std::invalid_argument for another name.
inline EquilibriumGuess symmetric_arch_equilibrium(const ArchParameters& parameters,
                                                   const std::string& name) {
  const ArchCoefficients c = arch_coefficients(parameters);
  const double n = parameters.N_T;
  const auto at = [](double X, double Y) { return EquilibriumGuess::at(State(X, Y, 0.0, 0.0)); };
  const auto below = [n](const char* mode, double load) {
    return EquilibriumGuess::absent("it needs an axial load N_T above the " + std::string(mode) +
                                    " Euler load P = " + format_number(load) +
                                    " N, got N_T = " + format_number(n) + " N");
  };
  if (name == "W1" || name == "W2") {
    if (!(n > c.P1())) return below("first", c.P1());
    const double xw = std::sqrt((n - c.P1()) / (c.e * c.G1));
    return at(name == "W1" ? xw : -xw, 0.0);
  }
  if (name == "S1" || name == "S2") {
    if (!(n > c.P2())) return below("second", c.P2());
    const double ys = std::sqrt((n - c.P2()) / (c.e * c.G2));
    return at(0.0, name == "S1" ? ys : -ys);
  }
  if (name == "H") return at(0.0, 0.0);
  throw std::invalid_argument("arch: unknown equilibrium '" + name + "'");
}

// The guess for equilibrium `name` of the possibly imperfect arch: the symmetric closed
// form, continued in the imperfection amplitudes (gamma_1, gamma_2) -> s (gamma_1, gamma_2),
// s = 0 ... 1, with the equilibrium solver. If the point disappears on the way (a fold), the
// last point reached is returned and its note says so.
inline EquilibriumGuess arch_equilibrium(const ArchParameters& parameters,
                                         const std::string& name) {
  EquilibriumGuess guess = symmetric_arch_equilibrium(parameters, name);
  if (!guess.state || (parameters.gamma_1 == 0.0 && parameters.gamma_2 == 0.0)) return guess;
  constexpr int kSteps = 10;
  for (int step = 1; step <= kSteps; ++step) {
    const double s = static_cast<double>(step) / kSteps;
    ArchParameters scaled = parameters;
    scaled.gamma_1 *= s;
    scaled.gamma_2 *= s;
    scaled.c_d = 0.0;  // equilibria do not depend on the damping
    const TwoDofModelSystem<ShallowArch> system{ShallowArch(scaled)};
    try {
      guess.state = solve_equilibrium(system, State(*guess.state)).state;
    } catch (const EquilibriumError&) {
      guess.note = "continuation from the symmetric arch failed at " + format_number(s) +
                   " of the imperfection: the point may have disappeared in a fold";
      break;
    }
  }
  return guess;
}

// The equilibria of the arch that exist for these parameters (arch_equilibrium), in the
// order of arch_equilibrium_names(). Throws std::invalid_argument for invalid parameters.
inline std::vector<ArchEquilibrium> arch_equilibria(const ArchParameters& parameters) {
  std::vector<ArchEquilibrium> out;
  for (const auto& [name, description] : arch_equilibrium_names()) {
    const EquilibriumGuess guess = arch_equilibrium(parameters, name);
    if (!guess.state) continue;
    out.push_back({name, guess.note.empty() ? description : description + " (" + guess.note + ")",
                   *guess.state});
  }
  return out;
}

inline ModelDescription<ShallowArch> ShallowArch::describe() {
  ModelDescription<ShallowArch> d(
      "arch",
      "snap-through of a shallow arch: two-mode Galerkin model (symmetric and antisymmetric "
      "buckling modes) with axial thermal load N_T, imperfections gamma_1, gamma_2 and linear "
      "viscous damping, clamped or simply supported ends");
  d.coordinates = {"X", "Y", "pX", "pY"};
  auto& t = d.parameters;
  t.choice("ends", &Parameters::ends,
           {{"clamped", ArchEnds::kClamped}, {"simply-supported", ArchEnds::kSimplySupported}},
           "end conditions: clamped (w = w' = 0) or simply-supported (w = w'' = 0); both in-plane "
           "immovable");
  t.real("E", &Parameters::E, "Pa", "Young's modulus").greater_than(0.0);
  t.real("rho", &Parameters::rho, "kg/m^3", "mass density").greater_than(0.0);
  t.real("L", &Parameters::L, "m", "span between the supports").greater_than(0.0);
  t.real("b", &Parameters::b, "m", "width of the rectangular cross-section").greater_than(0.0);
  t.real("d", &Parameters::d, "m", "thickness of the rectangular cross-section").greater_than(0.0);
  t.real("N_T", &Parameters::N_T, "N",
         "axial thermal (compressive) load; the symmetric arch has wells, saddles and a hilltop "
         "when N_T > P_2 (149.6 N clamped, 73.1 N simply supported, defaults)");
  t.real("gamma_1", &Parameters::gamma_1, "m",
         "initial imperfection amplitude of the first (symmetric) mode");
  t.real("gamma_2", &Parameters::gamma_2, "m",
         "initial imperfection amplitude of the second (antisymmetric) mode");
  t.real("c_d", &Parameters::c_d, "N s/m^2", "linear viscous damping coefficient per unit length")
      .at_least(0.0);
  for (const auto& [name, description] : arch_equilibrium_names()) {
    d.equilibrium(name, description, [name = name](const ShallowArch& arch) {
      return arch_equilibrium(arch.parameters(), name);
    });
  }
  return d;
}

}  // namespace escape

ESCAPE_REGISTER_MODEL(escape::ShallowArch);