#pragma once
// The spatial circular restricted three-body problem in the rotating frame, with optional
// linear drag: the three-degree-of-freedom extension of the planar problem (pcr3bp.hpp),
// with the same parameters, presets and drag options. Primaries m1 = 1 - mu at (-mu, 0, 0)
// and m2 = mu at (1 - mu, 0, 0), unit angular velocity about z; canonical coordinates
// (x, y, z, p_x, p_y, p_z) with xdot = p_x + y, ydot = p_y - x, zdot = p_z, and
//   H = ((p_x + y)^2 + (p_y - x)^2 + p_z^2) / 2 + U(x, y, z),
//   U = -(x^2 + y^2) / 2 - (1 - mu) / r1 - mu / r2 - mu (1 - mu) / 2.
// Drag with coefficient c_h:
//   internal (relative to the rotating frame):  Q = -c_h (p_x + y, p_y - x, p_z);
//   external (relative to the inertial frame):  Q = -c_h (p_x, p_y, p_z).
// The plane z = p_z = 0 is invariant, and on it H, Q and every derivative in the planar
// coordinates are the planar problem's, operation for operation. At a collinear point the
// vertical motion decouples: its frequency is omega_z = sqrt(mu_bar) (Pcr3bp::mu_bar),
// close to the planar centre frequency (3 % apart for Earth-Moon at L1).
//
// Collisions: any evaluation closer than Pcr3bp::kCollisionDistance to a primary throws
// escape::CollisionError naming the primary and the position.

#include <cmath>
#include <string>

#include "escape/core/format.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/core/register_model.hpp"

namespace escape {

class Cr3bp {
 public:
  using Parameters = Pcr3bpParameters;
  static constexpr int degrees_of_freedom = 3;

  // Throws std::invalid_argument naming the bad value, as Pcr3bp does.
  explicit Cr3bp(const Pcr3bpParameters& parameters = {}) : parameters_(parameters) {
    validate_parameters<Cr3bp>(parameters_);
    Pcr3bp::check_drag("cr3bp", parameters_);
  }

  static ModelDescription<Cr3bp> describe();

  const Pcr3bpParameters& parameters() const { return parameters_; }

  template <class T>
  T hamiltonian(const CoordinatesT<T, 3>& q, const CoordinatesT<T, 3>& p) const {
    const T vx = p[0] + q[1];
    const T vy = p[1] - q[0];
    return 0.5 * (vx * vx + vy * vy + p[2] * p[2]) + potential(q);
  }

  // The effective potential U(x, y, z) (gravity plus centrifugal).
  template <class T>
  T potential(const CoordinatesT<T, 3>& q) const {
    using std::sqrt;
    const double mu = parameters_.mu;
    const T x = q[0], y = q[1], z = q[2];
    const T dx1 = x + mu, dx2 = x - (1.0 - mu);
    const T r1_squared = dx1 * dx1 + y * y + z * z;
    const T r2_squared = dx2 * dx2 + y * y + z * z;
    check_collision(1, q, pcr3bp_detail::value_of(r1_squared));
    check_collision(2, q, pcr3bp_detail::value_of(r2_squared));
    const T r1 = sqrt(r1_squared), r2 = sqrt(r2_squared);
    return -0.5 * (x * x + y * y) - (1.0 - mu) / r1 - mu / r2 - 0.5 * mu * (1.0 - mu);
  }

  template <class T>
  CoordinatesT<T, 3> generalized_force(const CoordinatesT<T, 3>& q,
                                       const CoordinatesT<T, 3>& p) const {
    const T c(-parameters_.c_h);
    switch (parameters_.drag) {
      case Pcr3bpDrag::kInternal:
        return CoordinatesT<T, 3>(c * (p[0] + q[1]), c * (p[1] - q[0]), c * p[2]);
      case Pcr3bpDrag::kExternal:
        return CoordinatesT<T, 3>(c * p[0], c * p[1], c * p[2]);
      case Pcr3bpDrag::kNone:
        break;
    }
    return CoordinatesT<T, 3>(T(0.0) * p[0], T(0.0) * p[1], T(0.0) * p[2]);
  }

  // The undamped equilibrium state (x_e, y_e, 0, -y_e, x_e, 0) of L1..L5 (which = 1..5).
  static StateOf<3> lagrange_point(double mu, int which) {
    const State planar = Pcr3bp::lagrange_point(mu, which);
    StateOf<3> z;
    z << planar[0], planar[1], 0.0, planar[2], planar[3], 0.0;
    return z;
  }

 private:
  template <class T>
  static void check_collision(int primary, const CoordinatesT<T, 3>& q, double r_squared) {
    const double limit = Pcr3bp::kCollisionDistance;
    if (!(r_squared >= limit * limit)) {
      throw CollisionError("cr3bp: collision with primary m" + format_number(primary) +
                           " at (x, y, z) = (" + format_number(pcr3bp_detail::value_of(q[0])) +
                           ", " + format_number(pcr3bp_detail::value_of(q[1])) + ", " +
                           format_number(pcr3bp_detail::value_of(q[2])) + "): distance " +
                           format_number(std::sqrt(r_squared)) + " < " + format_number(limit) +
                           "; the Hamiltonian is singular there");
    }
  }

  Pcr3bpParameters parameters_;
};

inline ModelDescription<Cr3bp> Cr3bp::describe() {
  ModelDescription<Cr3bp> d(
      "cr3bp",
      "spatial circular restricted three-body problem in the rotating frame (mass parameter mu) "
      "with optional internal or external linear drag c_h");
  d.coordinates = {"x", "y", "z", "px", "py", "pz"};
  Pcr3bp::add_parameters(d.parameters);
  d.singularity("the primary m1", [](const Cr3bp& model) {
    return Eigen::VectorXd(Eigen::Vector3d(-model.parameters().mu, 0.0, 0.0));
  });
  d.singularity("the primary m2", [](const Cr3bp& model) {
    return Eigen::VectorXd(Eigen::Vector3d(1.0 - model.parameters().mu, 0.0, 0.0));
  });
  for (int i = 1; i <= 5; ++i) {
    d.equilibrium("L" + format_number(i), Pcr3bp::lagrange_description(i, degrees_of_freedom),
                  [i](const Cr3bp& model) {
                    const EquilibriumGuess planar = Pcr3bp::lagrange_guess(model.parameters(), i);
                    if (!planar.state) return planar;  // not resolved (tiny mu)
                    return EquilibriumGuess::at(lagrange_point(model.parameters().mu, i),
                                                planar.note);
                  });
  }
  return d;
}

}  // namespace escape

ESCAPE_REGISTER_MODEL(escape::Cr3bp);
