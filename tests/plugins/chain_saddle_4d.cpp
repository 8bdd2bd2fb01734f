// A saddle in four degrees of freedom: a quartic double well along x and three transverse
// oscillators whose frequencies the position along the neck shifts, with linear damping:
//   H = |p|^2 / 2 - x^2 / 2 + x^4 / 4 + sum_k (omega_k^2 y_k^2 + epsilon x^2 y_k^2) / 2,
//   Q = -c p,
// omega = (1.2, 1.7, 2.3). The saddle at the origin has lambda = 1 and the centre frequencies
// omega_k; Q = -c p damps each mode on its own, so beta1 = (-c + sqrt(c^2 + 4)) / 2 and the
// foci are -c / 2 +- i sqrt(omega_k^2 - c^2 / 4). Without damping the tube's trace on a section
// x = -d is the 5-sphere of centre-mode energy h: semi-axes sqrt(2h) along each p_k and
// sqrt(2h) / omega_k along each y_k.

#include "escape/core/register_model.hpp"

struct ChainSaddle4d {
  struct Parameters {
    double epsilon = 0.5;
    double c = 0.0;
  };
  static constexpr int degrees_of_freedom = 4;
  static constexpr double kOmega[3] = {1.2, 1.7, 2.3};
  Parameters parameters;

  template <class T>
  T hamiltonian(const escape::CoordinatesT<T, 4>& q, const escape::CoordinatesT<T, 4>& p) const {
    const T x2 = q[0] * q[0];
    T h = 0.5 * p.squaredNorm() - 0.5 * x2 + 0.25 * x2 * x2;
    for (int k = 0; k < 3; ++k) {
      const T y2 = q[k + 1] * q[k + 1];
      h += 0.5 * (kOmega[k] * kOmega[k] * y2 + parameters.epsilon * x2 * y2);
    }
    return h;
  }

  template <class T>
  escape::CoordinatesT<T, 4> generalized_force(const escape::CoordinatesT<T, 4>& /*q*/,
                                               const escape::CoordinatesT<T, 4>& p) const {
    return T(-parameters.c) * p;
  }

  static escape::ModelDescription<ChainSaddle4d> describe() {
    escape::ModelDescription<ChainSaddle4d> d(
        "chain_saddle_4d",
        "quartic double well along x with three transverse oscillators (omega = 1.2, 1.7, "
        "2.3) coupled by epsilon x^2 y_k^2 / 2, linear damping c");
    d.coordinates = {"x", "y1", "y2", "y3", "px", "py1", "py2", "py3"};
    d.parameters.real("epsilon", &Parameters::epsilon, "1", "coupling epsilon x^2 y_k^2 / 2");
    d.parameters.real("c", &Parameters::c, "1", "linear damping, Q = -c p").at_least(0.0);
    d.equilibrium("saddle", "the index-1 saddle at the origin", escape::StateOf<4>::Zero());
    return d;
  }
};

ESCAPE_REGISTER_MODEL(ChainSaddle4d);
