#pragma once
// Coupled roll-pitch motion of a ship (Zhong & Ross, sections 3.3 and 4.2, appendix A.2;
// after Nayfeh et al. and Naik & Ross 2017), in the non-dimensional variables of the
// appendix: X = phi / phi_e (roll over the roll angle of vanishing stability), Y =
// theta / (2 theta_e) (pitch), time omega_phi t. With R = omega_theta / omega_phi,
//   L = Xdot^2 / 2 + Ydot^2 / R^2 - V,   V(X, Y) = X^2 / 2 + Y^2 - X^2 Y,
//   p_X = Xdot,  p_Y = 2 Ydot / R^2,
//   H = p_X^2 / 2 + R^2 p_Y^2 / 4 + V(X, Y).
// Viscous roll and pitch damping, tau_phi = -c1 phidot, tau_theta = -c2 thetadot, give
// F_X = -c_1 Xdot and F_Y = -c_2 Ydot with the non-dimensional coefficients
// c_1 = c1 / (I_xx omega_phi), c_2 = c2 / (I_yy omega_phi), i.e. the generalized force
//   Q = (F_X, 2 F_Y / R^2) = (-c_1 p_X, -c_2 p_Y).
// Equilibria: the upright ship (0, 0) (center x center) and the two index-1 saddles
// (+-1, 1/2) where the ship capsizes to either side.

#include "escape/core/register_model.hpp"

namespace escape {

struct ShipParameters {
  double R = 1.81;   // pitch / roll natural frequency ratio omega_theta / omega_phi [1]
  double c_1 = 0.0;  // roll damping c1 / (I_xx omega_phi) [1]
  double c_2 = 0.0;  // pitch damping c2 / (I_yy omega_phi) [1]
};

class ShipRollPitch {
 public:
  using Parameters = ShipParameters;
  static constexpr int degrees_of_freedom = 2;

  // Throws std::invalid_argument naming the bad value.
  explicit ShipRollPitch(const ShipParameters& parameters = {}) : parameters_(parameters) {
    validate_parameters<ShipRollPitch>(parameters_);
  }

  static ModelDescription<ShipRollPitch> describe();

  const ShipParameters& parameters() const { return parameters_; }

  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const double r2 = parameters_.R * parameters_.R;
    return 0.5 * p[0] * p[0] + 0.25 * r2 * p[1] * p[1] + potential(q);
  }

  template <class T>
  T potential(const Vector2T<T>& q) const {
    return 0.5 * q[0] * q[0] + q[1] * q[1] - q[0] * q[0] * q[1];
  }

  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& /*q*/, const Vector2T<T>& p) const {
    return Vector2T<T>(T(-parameters_.c_1) * p[0], T(-parameters_.c_2) * p[1]);
  }

 private:
  ShipParameters parameters_;
};

inline ModelDescription<ShipRollPitch> ShipRollPitch::describe() {
  ModelDescription<ShipRollPitch> d(
      "ship",
      "coupled roll-pitch ship motion (non-dimensional, frequency ratio R) with linear roll and "
      "pitch damping c_1, c_2; capsize across the saddles at (X, Y) = (+-1, 1/2)");
  d.coordinates = {"X", "Y", "pX", "pY"};
  d.parameters
      .real("R", &Parameters::R, "1",
            "ratio of the natural pitch to roll frequencies, omega_theta / omega_phi")
      .greater_than(0.0);
  d.parameters
      .real("c_1", &Parameters::c_1, "1", "roll damping c1 / (I_xx omega_phi) (torque -c1 phidot)")
      .at_least(0.0);
  d.parameters
      .real("c_2", &Parameters::c_2, "1",
            "pitch damping c2 / (I_yy omega_phi) (torque -c2 thetadot)")
      .at_least(0.0);
  const auto at = [](double x, double y) { return State(x, y, 0.0, 0.0); };
  d.equilibrium("saddle+", "index-1 saddle at (X, Y) = (1, 1/2): capsize to positive roll",
                at(1.0, 0.5));
  d.equilibrium("saddle-", "index-1 saddle at (X, Y) = (-1, 1/2): capsize to negative roll",
                at(-1.0, 0.5));
  d.equilibrium("upright", "the upright ship at the origin (center x center)", at(0.0, 0.0));
  return d;
}

}  // namespace escape

ESCAPE_REGISTER_MODEL(escape::ShipRollPitch);
