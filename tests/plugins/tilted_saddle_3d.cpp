// A tilted double well in three degrees of freedom, with two transverse oscillators whose
// frequencies the position along the neck shifts, and linear damping:
//   H = |p|^2 / 2 - alpha x^2 / 2 + beta x^4 / 4 + f x + (omega_y^2 y^2 + omega_z^2 z^2) / 2
//       + epsilon x^2 (y^2 + z^2) / 2,
//   Q = -c p.
// Its equilibria have p = 0, y = z = 0 and f = alpha x - beta x^3 (Q vanishes there). The
// middle one (|x| < sqrt(alpha / (3 beta))) is an index-1 saddle with lambda =
// sqrt(alpha - 3 beta x^2) and centre frequencies sqrt(omega_y^2 + epsilon x^2),
// sqrt(omega_z^2 + epsilon x^2); as the tilt f grows it meets the well W+ in a fold at
// f = (2 alpha / 3) sqrt(alpha / (3 beta)), x = sqrt(alpha / (3 beta)). The tests continue it
// through that fold with closed forms to check against.

#include <cmath>

#include "escape/core/register_model.hpp"

struct TiltedSaddle3d {
  struct Parameters {
    double alpha = 1.0;
    double beta = 1.0;
    double f = 0.0;
    double omega_y = 1.5;
    double omega_z = 2.5;
    double epsilon = 0.5;
    double c = 0.0;
  };
  static constexpr int degrees_of_freedom = 3;
  Parameters parameters;

  template <class T>
  T hamiltonian(const escape::CoordinatesT<T, 3>& q, const escape::CoordinatesT<T, 3>& p) const {
    const Parameters& k = parameters;
    const T x2 = q[0] * q[0];
    const T y2 = q[1] * q[1];
    const T z2 = q[2] * q[2];
    return 0.5 * p.squaredNorm() - 0.5 * k.alpha * x2 + 0.25 * k.beta * x2 * x2 + k.f * q[0] +
           0.5 * (k.omega_y * k.omega_y * y2 + k.omega_z * k.omega_z * z2) +
           0.5 * k.epsilon * x2 * (y2 + z2);
  }

  template <class T>
  escape::CoordinatesT<T, 3> generalized_force(const escape::CoordinatesT<T, 3>& /*q*/,
                                               const escape::CoordinatesT<T, 3>& p) const {
    return T(-parameters.c) * p;
  }

  static escape::ModelDescription<TiltedSaddle3d> describe() {
    escape::ModelDescription<TiltedSaddle3d> d(
        "tilted_saddle_3d",
        "tilted double well along x with two transverse oscillators coupled by epsilon x^2 "
        "(y^2 + z^2) / 2, linear damping c");
    d.coordinates = {"x", "y", "z", "px", "py", "pz"};
    d.parameters.real("alpha", &Parameters::alpha, "1", "curvature across the neck")
        .greater_than(0.0);
    d.parameters.real("beta", &Parameters::beta, "1", "quartic stiffness along x")
        .greater_than(0.0);
    d.parameters.real("f", &Parameters::f, "1", "tilt f x of the double well");
    d.parameters.real("omega_y", &Parameters::omega_y, "1", "frequency along y").greater_than(0.0);
    d.parameters.real("omega_z", &Parameters::omega_z, "1", "frequency along z").greater_than(0.0);
    d.parameters.real("epsilon", &Parameters::epsilon, "1", "coupling epsilon x^2 (y^2 + z^2) / 2");
    d.parameters.real("c", &Parameters::c, "1", "linear damping, Q = -c p").at_least(0.0);
    d.equilibrium("saddle", "the index-1 saddle, at the origin for f = 0",
                  escape::StateOf<3>::Zero());
    d.equilibrium("W+", "the well at x = +sqrt(alpha / beta) for f = 0",
                  [](const TiltedSaddle3d& model) {
                    Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
                    z[0] = std::sqrt(model.parameters.alpha / model.parameters.beta);
                    return escape::EquilibriumGuess::at(z);
                  });
    return d;
  }
};

ESCAPE_REGISTER_MODEL(TiltedSaddle3d);
