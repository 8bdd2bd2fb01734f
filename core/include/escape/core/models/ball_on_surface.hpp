#pragma once
// A ball (or particle) moving on the saddle surface z = h(x, y) = (k1 x^2 + k2 y^2) / 2,
// which may rotate about the vertical axis with angular velocity omega (Zhong & Ross,
// sections 3.1 and 4.1, appendix A.3). Coordinates are the position (x, y) in the frame of
// the surface and the conjugate momenta (p_x, p_y).
//
// Kinetic energy K = I/2 |v_N|^2 with v_N the inertial velocity (I = 1 for a sliding
// particle, I = 7/5 for a ball rolling without slipping), potential U = g h(x, y). With
// G = I_2 + grad h grad h^T, a = omega (-y, x) and v = (xdot, ydot) in the rotating frame,
//   p = I (G v + a),
//   H = (p - I a)^T G^{-1} (p - I a) / (2 I) - I omega^2 (x^2 + y^2) / 2 + g h(x, y).
// Damping (Rayleigh, linear in the velocity, coefficient c_d):
//   internal (relative to the surface): Q = -c_d G v,
//   external (relative to the inertial frame): Q = -c_d (G v + a).

#include "escape/core/register_model.hpp"

namespace escape {

enum class BallDamping { kInternal, kExternal };

struct BallParameters {
  double k1 = -5.91;     // surface curvature along x [1/m]; k1 < 0 < k2 makes x the neck axis
  double k2 = 3.94;      // surface curvature along y [1/m]
  double g = 9.81;       // gravitational acceleration [m/s^2]
  double I = 7.0 / 5.0;  // inertia factor: 1 sliding particle, 7/5 rolling ball [1]
  double omega = 0.0;    // angular velocity of the surface [rad/s]
  double c_d = 0.0;      // damping coefficient per unit mass [1/s]
  BallDamping damping = BallDamping::kInternal;
};

class BallOnSurface {
 public:
  using Parameters = BallParameters;
  static constexpr int degrees_of_freedom = 2;

  // Throws std::invalid_argument naming the bad value.
  explicit BallOnSurface(const BallParameters& parameters = {}) : parameters_(parameters) {
    validate_parameters<BallOnSurface>(parameters_);
  }

  static ModelDescription<BallOnSurface> describe();

  const BallParameters& parameters() const { return parameters_; }

  template <class T>
  T hamiltonian(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const auto& c = parameters_;
    const Vector2T<T> n = surface_gradient(q);
    const Vector2T<T> a = frame_velocity(q);
    const Vector2T<T> w = p - T(c.I) * a;
    // w^T G^{-1} w with G^{-1} = I_2 - n n^T / (1 + |n|^2) (Sherman-Morrison).
    const T nw = n.dot(w);
    const T quadratic = w.dot(w) - nw * nw / (1.0 + n.dot(n));
    return quadratic / (2.0 * c.I) - 0.5 * c.I * c.omega * c.omega * q.dot(q) +
           c.g * surface_height(q);
  }

  template <class T>
  Vector2T<T> generalized_force(const Vector2T<T>& q, const Vector2T<T>& p) const {
    const auto& c = parameters_;
    const Vector2T<T> n = surface_gradient(q);
    const Vector2T<T> a = frame_velocity(q);
    // Velocity in the rotating frame, v = G^{-1} (p / I - a).
    const Vector2T<T> w = p / T(c.I) - a;
    const Vector2T<T> v = w - n * (n.dot(w) / (1.0 + n.dot(n)));
    Vector2T<T> gv = v + n * n.dot(v);  // G v
    if (c.damping == BallDamping::kExternal) {
      gv += a;
    }
    return T(-c.c_d) * gv;
  }

  template <class T>
  T surface_height(const Vector2T<T>& q) const {
    return 0.5 * (parameters_.k1 * q[0] * q[0] + parameters_.k2 * q[1] * q[1]);
  }

 private:
  template <class T>
  Vector2T<T> surface_gradient(const Vector2T<T>& q) const {
    return Vector2T<T>(T(parameters_.k1) * q[0], T(parameters_.k2) * q[1]);
  }
  // omega x r, the velocity of the surface point under the ball.
  template <class T>
  Vector2T<T> frame_velocity(const Vector2T<T>& q) const {
    return Vector2T<T>(T(-parameters_.omega) * q[1], T(parameters_.omega) * q[0]);
  }

  BallParameters parameters_;
};

inline ModelDescription<BallOnSurface> BallOnSurface::describe() {
  ModelDescription<BallOnSurface> d(
      "ball",
      "ball or particle on the saddle surface z = (k1 x^2 + k2 y^2)/2, stationary or rotating "
      "with angular velocity omega, with internal or external linear damping");
  d.coordinates = {"x", "y", "px", "py"};
  const char* saddle = "the surface has no saddle with its neck along x unless k1 < 0 < k2";
  d.parameters
      .real("k1", &Parameters::k1, "1/m", "surface curvature along x (k1 < 0: the neck axis)")
      .less_than(0.0)
      .because(saddle);
  d.parameters.real("k2", &Parameters::k2, "1/m", "surface curvature along y (k2 > 0)")
      .greater_than(0.0)
      .because(saddle);
  d.parameters.real("g", &Parameters::g, "m/s^2", "gravitational acceleration").greater_than(0.0);
  d.parameters
      .real("I", &Parameters::I, "1",
            "inertia factor: 1 for a sliding particle, 7/5 for a rolling ball")
      .greater_than(0.0)
      .because("1 for a particle, 7/5 for a rolling ball");
  d.parameters.real("omega", &Parameters::omega, "rad/s",
                    "angular velocity of the surface about the vertical");
  d.parameters
      .real("c_d", &Parameters::c_d, "1/s", "linear viscous damping coefficient (per unit mass)")
      .at_least(0.0);
  d.parameters.choice("damping", &Parameters::damping,
                      {{"internal", BallDamping::kInternal}, {"external", BallDamping::kExternal}},
                      "internal: proportional to the velocity relative to the surface; external: "
                      "to the inertial velocity");
  d.equilibrium("saddle", "the saddle point of the surface at the origin", State::Zero());
  return d;
}

}  // namespace escape

ESCAPE_REGISTER_MODEL(escape::BallOnSurface);
