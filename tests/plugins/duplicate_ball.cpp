// A plugin model that takes the name of a built-in model ("ball"): loading it must fail.
#include "escape/core/register_model.hpp"

struct AnotherBall {
  struct Parameters {
    double k = 1.0;
  };
  static constexpr int degrees_of_freedom = 2;
  Parameters parameters;

  template <class T>
  T hamiltonian(const escape::Vector2T<T>& q, const escape::Vector2T<T>& p) const {
    return 0.5 * p.dot(p) + 0.5 * parameters.k * (q[1] * q[1] - q[0] * q[0]);
  }

  static escape::ModelDescription<AnotherBall> describe() {
    escape::ModelDescription<AnotherBall> d("ball", "a model named like a built-in one");
    d.coordinates = {"x", "y", "px", "py"};
    d.parameters.real("k", &Parameters::k, "1", "stiffness");
    d.equilibrium("saddle", "the origin", escape::State::Zero());
    return d;
  }
};

ESCAPE_REGISTER_MODEL(AnotherBall);
