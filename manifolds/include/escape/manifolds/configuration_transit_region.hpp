#pragma once
// The nonlinear region of transition in position space: the positions from which an orbit
// of initial energy h can go either way through the neck (Zhong & Ross, section 5.3, the
// dark grey region of the PCR3BP-with-drag figure). It is the nonlinear counterpart of the
// ellipse of transition of configuration_region.hpp.
//
// Definition. At a position x the momenta of energy E(x, p) = h form an ellipse (E is the
// full H - H(z*) or the quadratic H2, see energy_section.hpp; both are quadratic in p for
// mechanical systems, which is checked). Integrated forward, each such state leaves the
// neck through the right or the left bounding section (neck_classifier.hpp). x belongs to
// the region when both exits occur among its momenta, i.e. when the stable manifold of the
// saddle at energy h passes over x. In the linear system this is exactly the ellipse of
// transition: there the boundary {k1 = 0} meets the momentum ellipse. (Forward exits are
// used, not the start side: near the dividing surface the sign of xi depends on the
// momentum, and "exit differs from start side" would count orbits that merely turn.)
// On the left of the saddle the rarer exit is the right one: those are the transit orbits,
// and their initial velocities form the wedge of velocity.
//
// Method. Rays leave the reference ellipse's centre (normally the equilibrium; reference =
// the linear ellipse of transition) in its normalized coordinates, x(r) = centre +
// shape^(-1/2) r (cos a, sin a), so the linear region is r <= 1. Along a ray, the minority
// exit m (the linear prediction: the sign of k1 outside the ellipse, opposite to it) occurs
// in a tongue of the (r, psi) plane, psi the angle of the momentum on its ellipse,
// p(psi) = p_c + K (cos psi, sin psi), K = sqrt(2 (h - E_min)) P^(-1/2) with P = d2E/dp2.
// The tongue's tip is the boundary point:
//   R(a) = max over psi of r_m(psi),   r_m(psi) = the end of the minority exit along psi,
// r_m by bisection in r (to `tolerance`), the maximum by Brent's method (Boost) in psi
// around the linear prediction psi* (where the linear k1 is tangent to the momentum
// ellipse). A ray is checked at the end: at R the other exit must occur (at psi* + pi);
// otherwise the minority side is taken the other way and the ray redone. Positions beyond
// the zero-velocity curve (no momentum of energy h) and states outside the neck count as
// "no minority exit". Rays run in parallel threads.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/ellipse.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/neck_classifier.hpp"

namespace escape {

struct TransitRegionOptions {
  int rays = 64;
  double tolerance = 1e-8;  // bisection in r, in units of the reference ellipse
  // Brent's search in psi: half width of the first bracket around the linear prediction
  // (widened up to `max_widenings` times when the maximum lands on its edge).
  double search_half_width = 0.4;
  int max_widenings = 3;
  // Brent stops when psi is known to this (radians); 0: sqrt(tolerance), enough since r_m
  // is flat at its maximum (an error d in psi costs O(d^2) in R).
  double angle_tolerance = 0.0;
  int max_brent_iterations = 40;
  double step = 0.02;  // first bracket step in r around the best radius so far
  int max_steps = 40;  // bracket steps (doubling) before a ray fails
  int threads = 0;     // 0: all hardware threads

  bool IsValid(std::string* error) const;
};

struct TransitRegionRay {
  double angle = 0.0;  // a, in the reference's normalized coordinates
  bool ok = false;
  std::string failure;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // boundary position, displacement from z*
  double radius = 0.0;                              // R, in reference units
  double momentum_angle = 0.0;                      // psi at the tip
  int minority_exit = 0;        // +1: the rare exit is the right one (ray on the left), -1 left
  State state = State::Zero();  // the tip state (absolute), on the minority side
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // its velocity (dq/dt)
  int brent_evaluations = 0;                           // r_m evaluations
  int integrations = 0;
  int undecided = 0;
};

struct TransitRegionSummary {
  int rays = 0;
  int rays_ok = 0;
  int rays_failed = 0;
  int rays_redone = 0;  // minority side flipped by the final check
  long integrations = 0;
  int undecided = 0;
  int threads = 0;
  double tolerance = 0.0;
  double wall_seconds = 0.0;

  std::string BriefReport() const;
};

struct TransitRegion {
  std::vector<TransitRegionRay> rays;
  TransitRegionSummary summary;

  // Boundary positions (displacements from the equilibrium) of the successful rays.
  std::vector<Eigen::Vector2d> points() const;
};

// The momenta of energy h at one position: p(psi) = center + axes (cos psi, sin psi).
struct MomentumEllipse {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // absolute momentum minimizing E
  Eigen::Matrix2d axes = Eigen::Matrix2d::Zero();
  double kinetic = 0.0;  // h - min_p E > 0

  Eigen::Vector2d momentum(double psi) const;
};

// Energy E of `mode` as a function of the momentum at a fixed position of a 2-DOF model.
class PositionEnergy {
 public:
  // Throws std::invalid_argument for h <= 0 or a saddle of other than 2 degrees of freedom.
  PositionEnergy(const DynamicalSystem& system, const Saddle& saddle, double energy,
                 EnergyMode mode);

  double energy() const { return energy_; }
  double energy_of(const State& z) const;
  // The momentum ellipse at displacement dx from the equilibrium position, or nothing
  // beyond the zero-velocity curve. Throws std::domain_error if E is not quadratic (to
  // 1e-9) or not convex in the momenta there.
  std::optional<MomentumEllipse> momenta(const Eigen::Vector2d& dx) const;
  // The absolute state at displacement dx with momentum p.
  State state(const Eigen::Vector2d& dx, const Eigen::Vector2d& p) const;

 private:
  const DynamicalSystem& system_;
  TwoDofSaddle saddle_;  // the fixed-size form (two_dof_saddle): positions and momenta in 2-D
  double energy_;
  EnergyMode mode_;
  double saddle_energy_;
};

// The region in the position plane of a 2-DOF model. Throws std::invalid_argument for invalid
// options, h <= 0 or a saddle of other than 2 degrees of freedom. Failed rays are reported in
// the result (reason in TransitRegionRay::failure), never silently dropped.
TransitRegion configuration_transit_region(const DynamicalSystem& system, const Saddle& saddle,
                                           const NeckClassifier& neck, double energy,
                                           EnergyMode mode, const Ellipse2& reference,
                                           const TransitRegionOptions& options = {});

}  // namespace escape
