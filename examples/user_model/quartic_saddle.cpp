// The coupled quartic saddle: a double well along x, an oscillator of frequency omega along
// y, coupled by epsilon x^2 y^2 / 2, with linear damping:
//   H = (px^2 + py^2)/2 - alpha x^2/2 + beta x^4/4 + omega^2 y^2/2 + epsilon x^2 y^2/2,
//   Q = -c (px, py).
// The origin is an index-1 saddle (lambda = sqrt(alpha), omega_p = omega without damping)
// between the wells W+ and W- at x = +-sqrt(alpha / beta).
//
// This one file is the whole model. Build it into a plugin (CMakeLists.txt beside it) and
// run any escape command on it:
//   escape --plugin ./quartic_saddle.so linearize --model quartic_saddle --set c=0.1

#include <cmath>
#include <escape/core/register_model.hpp>

struct QuarticSaddle {
  struct Parameters {
    double alpha = 1.0;
    double beta = 1.0;
    double omega = 1.5;
    double epsilon = 0.5;
    double c = 0.0;
  };
  static constexpr int degrees_of_freedom = 2;

  Parameters parameters;

  template <class T>
  T hamiltonian(const escape::Vector2T<T>& q, const escape::Vector2T<T>& p) const {
    const Parameters& k = parameters;
    const T x2 = q[0] * q[0];
    const T y2 = q[1] * q[1];
    return 0.5 * p.dot(p) - 0.5 * k.alpha * x2 + 0.25 * k.beta * x2 * x2 +
           0.5 * k.omega * k.omega * y2 + 0.5 * k.epsilon * x2 * y2;
  }

  template <class T>
  escape::Vector2T<T> generalized_force(const escape::Vector2T<T>& /*q*/,
                                        const escape::Vector2T<T>& p) const {
    return T(-parameters.c) * p;
  }

  static escape::ModelDescription<QuarticSaddle> describe() {
    escape::ModelDescription<QuarticSaddle> d(
        "quartic_saddle",
        "coupled quartic saddle: a double well along x, an oscillator along y, coupled by "
        "epsilon x^2 y^2 / 2, with linear damping c");
    d.coordinates = {"x", "y", "px", "py"};
    d.parameters
        .real("alpha", &Parameters::alpha, "1", "curvature of the potential across the neck")
        .greater_than(0.0)
        .because("the origin is a saddle only for alpha > 0");
    d.parameters.real("beta", &Parameters::beta, "1", "quartic stiffness along x")
        .greater_than(0.0)
        .because("the wells at x = +-sqrt(alpha / beta) need beta > 0");
    d.parameters.real("omega", &Parameters::omega, "1", "frequency of the oscillator along y")
        .greater_than(0.0);
    d.parameters.real("epsilon", &Parameters::epsilon, "1", "coupling epsilon x^2 y^2 / 2");
    d.parameters.real("c", &Parameters::c, "1", "linear damping, Q = -c (px, py)").at_least(0.0);
    d.equilibrium("saddle", "the index-1 saddle at the origin", escape::State::Zero());
    const auto well = [](double side) {
      return [side](const QuarticSaddle& model) {
        const double x = side * std::sqrt(model.parameters.alpha / model.parameters.beta);
        return escape::EquilibriumGuess::at(escape::State(x, 0.0, 0.0, 0.0));
      };
    };
    d.equilibrium("W+", "the well at x = +sqrt(alpha / beta)", well(1.0));
    d.equilibrium("W-", "the well at x = -sqrt(alpha / beta)", well(-1.0));
    return d;
  }
};

ESCAPE_REGISTER_MODEL(QuarticSaddle);
