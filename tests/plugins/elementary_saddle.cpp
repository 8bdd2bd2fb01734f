// A saddle written with every elementary function of escape/core/elementary_functions.hpp,
// so that each runs through the whole pipeline (equilibrium, linearization, the flows, the
// boundary methods with the recorded tape) in every scalar the library evaluates models with.
// Every term vanishes with its gradient at the origin; the sums of their second derivatives
// there are known (across: d2/dx2 = 38/3, along: d2/dy2 = 9, coupling: d2/dxdy = 4), and
// the weights below scale each sum to one, so that with
//   H = |p|^2 / 2 - alpha across + omega^2 along + epsilon coupling + beta x^4 / 4,
//   Q = -c (tanh px, atan py),
// the saddle at the origin has Hess V = [[-alpha, epsilon], [epsilon, omega^2]].

#include <cmath>
#include <numbers>

#include "escape/core/register_model.hpp"

struct ElementarySaddle {
  struct Parameters {
    double alpha = 1.0;
    double omega = 1.5;
    double epsilon = 0.1;
    double beta = 1.0;
    double c = 0.0;
  };
  static constexpr int degrees_of_freedom = 2;
  Parameters parameters;

  template <class T>
  T hamiltonian(const escape::Vector2T<T>& q, const escape::Vector2T<T>& p) const {
    using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cbrt, std::cos, std::cosh,
        std::exp, std::hypot, std::log, std::pow, std::sin, std::sinh, std::sqrt, std::tan,
        std::tanh;
    const Parameters& k = parameters;
    const T x = q[0], y = q[1];
    const T x2 = x * x, y2 = y * y;
    const T shifted = abs(x - 2.0) - 2.0;  // -x near the origin
    // Hessians at 0 (d^2/dx^2): 1 + 2 + 2 + 2 + 2 + 2/3 + 1 + 2 = 38/3.
    const T across = (cosh(x) - 1.0) + log(1.0 + x2) + x * sinh(x) + atan(x2) + x * tan(x) +
                     (cbrt(1.0 + x2) - 1.0) + (hypot(1.0, x) - 1.0) + shifted * shifted;
    // d^2/dy^2: 1 + 1 + 2 + 3 + 2 = 9.
    const T along = (1.0 - cos(y)) + (sqrt(1.0 + y2) - 1.0) + y * asin(y) +
                    (pow(1.0 + y2, 1.5) - 1.0) + atan2(y2, 1.0 + x2);
    // d^2/dx dy: 1 + 1 + 1 + 1 = 4.
    const T xy = x * y;
    const T coupling =
        (exp(xy) - 1.0) + tanh(x) * tanh(y) + (0.5 * std::numbers::pi - acos(xy)) + sin(x) * sin(y);
    return 0.5 * p.dot(p) - k.alpha * (3.0 / 38.0) * across +
           k.omega * k.omega * (1.0 / 9.0) * along + k.epsilon * 0.25 * coupling +
           0.25 * k.beta * pow(x, 4);
  }

  template <class T>
  escape::Vector2T<T> generalized_force(const escape::Vector2T<T>& /*q*/,
                                        const escape::Vector2T<T>& p) const {
    using std::atan, std::tanh;
    return escape::Vector2T<T>(-parameters.c * tanh(p[0]), -parameters.c * atan(p[1]));
  }

  static escape::ModelDescription<ElementarySaddle> describe() {
    escape::ModelDescription<ElementarySaddle> d(
        "elementary_saddle", "a saddle written with every elementary function of the library");
    d.coordinates = {"x", "y", "px", "py"};
    d.parameters.real("alpha", &Parameters::alpha, "1", "curvature across the neck")
        .greater_than(0.0);
    d.parameters.real("omega", &Parameters::omega, "1", "frequency along the neck")
        .greater_than(0.0);
    d.parameters.real("epsilon", &Parameters::epsilon, "1", "coupling of x and y");
    d.parameters.real("beta", &Parameters::beta, "1", "quartic stiffness along x").at_least(0.0);
    d.parameters.real("c", &Parameters::c, "1", "damping, Q = -c (tanh px, atan py)").at_least(0.0);
    d.equilibrium("saddle", "the index-1 saddle at the origin", escape::State::Zero());
    return d;
  }
};

ESCAPE_REGISTER_MODEL(ElementarySaddle);
