// A plugin model whose coordinates are named x, x, px, px: sections and --at would not know
// which is meant, so the host refuses it.
#include "escape/core/register_model.hpp"

struct TwiceX {
  struct Parameters {
    double k = 1.0;
  };
  static constexpr int degrees_of_freedom = 2;
  Parameters parameters;

  template <class T>
  T hamiltonian(const escape::Vector2T<T>& q, const escape::Vector2T<T>& p) const {
    return 0.5 * p.dot(p) + 0.5 * parameters.k * (q[1] * q[1] - q[0] * q[0]);
  }

  static escape::ModelDescription<TwiceX> describe() {
    escape::ModelDescription<TwiceX> d("twice_x", "two coordinates named x");
    d.coordinates = {"x", "x", "px", "px"};
    d.parameters.real("k", &Parameters::k, "1", "stiffness");
    d.equilibrium("saddle", "the origin", escape::State::Zero());
    return d;
  }
};

ESCAPE_REGISTER_MODEL(TwiceX);
