#pragma once
// Models that cannot be evaluated everywhere, for the messages of the methods that evaluate
// them: each is the quadratic saddle H = |p|^2 / 2 + (omega^2 y^2 - x^2) / 2 with damping
// Q = -c p and one defect:
//   nan_at_saddle   H is NaN at the saddle (a square root of x - 1)
//   nan_away        H is NaN where x^2 + y^2 > radius^2 (0 * sqrt(radius^2 - r^2))
//   throwing        H throws std::domain_error where x^2 + y^2 >= radius^2
//   cone            H has a cone point at the saddle (- hypot(x, y)): not differentiable there
// Compiled into the plugin misbehaving_models (for the command-line tests) and included by
// the library's tests, which build the systems without the catalogue.

#include <cmath>
#include <stdexcept>

#include "escape/core/register_model.hpp"

namespace escape::test_models {

struct SaddleParameters {
  double omega = 1.5;
  double radius = 0.05;
  double c = 0.0;
};

template <class T>
T quadratic_saddle(const Vector2T<T>& q, const Vector2T<T>& p, double omega) {
  return 0.5 * p.dot(p) + 0.5 * (omega * omega * q[1] * q[1] - q[0] * q[0]);
}

template <class M>
ModelDescription<M> saddle_description(const char* name, const char* summary) {
  ModelDescription<M> d(name, summary);
  d.coordinates = {"x", "y", "px", "py"};
  d.parameters.real("omega", &SaddleParameters::omega, "1", "frequency across the neck")
      .greater_than(0.0);
  d.parameters.real("radius", &SaddleParameters::radius, "1", "where the defect starts")
      .at_least(0.0);
  d.parameters.real("c", &SaddleParameters::c, "1", "linear damping, Q = -c p").at_least(0.0);
  d.equilibrium("saddle", "the saddle at the origin", State::Zero());
  return d;
}

// What the four share: the parameters, and the damping Q = -c p.
struct DampedSaddle {
  using Parameters = SaddleParameters;
  static constexpr int degrees_of_freedom = 2;
  Parameters parameters;
  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& /*q*/, const Vector2T<T>& p) const {
    return T(-parameters.c) * p;
  }
};

struct NanAtSaddle : DampedSaddle {
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    using std::sqrt;
    return quadratic_saddle(q, p, parameters.omega) + sqrt(q[0] - 1.0);
  }
  static ModelDescription<NanAtSaddle> describe() {
    return saddle_description<NanAtSaddle>("nan_at_saddle", "H is NaN at the saddle");
  }
};

struct NanAway : DampedSaddle {
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    using std::sqrt;
    const double r2 = parameters.radius * parameters.radius;
    return quadratic_saddle(q, p, parameters.omega) + 0.0 * sqrt(r2 - q.dot(q));
  }
  static ModelDescription<NanAway> describe() {
    return saddle_description<NanAway>("nan_away", "H is NaN beyond a radius from the saddle");
  }
};

struct Throwing : DampedSaddle {
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    if (!(q.dot(q) < T(parameters.radius * parameters.radius))) {
      throw std::domain_error("throwing: H is undefined this far from the saddle");
    }
    return quadratic_saddle(q, p, parameters.omega);
  }
  static ModelDescription<Throwing> describe() {
    return saddle_description<Throwing>("throwing", "H throws beyond a radius from the saddle");
  }
};

struct Cone : DampedSaddle {
  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    using std::hypot;
    return quadratic_saddle(q, p, parameters.omega) - 0.1 * hypot(q[0], q[1]);
  }
  static ModelDescription<Cone> describe() {
    return saddle_description<Cone>("cone", "H has a cone point at the saddle");
  }
};

}  // namespace escape::test_models
