#pragma once
// The linear boundary of transit orbits of initial energy h (Zhong & Ross, sections 2,
// 3.1 and 4.1): the set of initial conditions of energy H2 = h that are asymptotic to the
// saddle,
//   {l . dz = 0} intersected with {H2(dz) = h},
// where l is the functional whose sign decides escape forward in time:
//   conservative: l = q1 (row 0 of C^-1): the transition tube, a cylinder S^1 x R;
//   dissipative:  l = n, the left eigenvector of A = M + D for its positive eigenvalue
//                 (the paper's null-space method): the transition ellipsoid, a 2-sphere.
// For the conservative case the unstable tube {p1 = 0} is available too.
// Energies are the model's own H2 (canonical coordinates); the paper's re-scaled h for
// the ball is ours divided by I.

#include <optional>
#include <string>
#include <vector>

#include "escape/core/ellipse.hpp"
#include "escape/core/linear_classifier.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/normal_form.hpp"
#include "escape/core/section.hpp"
#include "escape/core/types.hpp"

namespace escape {

enum class BoundaryKind { kTube, kEllipsoid };
enum class TubeBranch { kStable, kUnstable };

std::string to_string(BoundaryKind kind);

// The trace of the boundary on a section, in the section's free coordinates (u, v).
struct TwoDofSectionTrace {
  bool empty = true;  // no transit through this section at this energy
  std::string reason;
  Ellipse2 ellipse;                     // valid when !empty
  std::vector<Eigen::Vector2d> points;  // on the ellipse, in (u, v)
  std::vector<State> states;            // the same points as full displacements dz
  // Fraction of trace points whose velocity crosses the section towards the saddle (1 for
  // a transverse section on the approach side).
  double toward_saddle_fraction = 0.0;
};

class LinearTransitionBoundary {
 public:
  // `energy` is h > 0, the value of H2 on the boundary. Throws std::invalid_argument for an
  // h that is not a finite number > 0 (or so large that the ellipsoid overflows;
  // linear_geometry_inputs.hpp), a non-saddle A, or an unstable branch asked of a
  // dissipative system.
  LinearTransitionBoundary(const TwoDofLinearization& linearization,
                           const SaddleNormalForm& normal_form, double energy,
                           TubeBranch branch = TubeBranch::kStable);

  BoundaryKind kind() const { return kind_; }
  double energy() const { return energy_; }
  // l: the boundary is {l . dz = 0, H2 = h}.
  const State& functional() const { return functional_; }
  const LinearClassifier& classifier() const { return classifier_; }
  const TwoDofLinearization& linearization() const { return linearization_; }
  const SaddleNormalForm& normal_form() const { return normal_form_; }

  double quadratic_energy(const State& dz) const { return linearization_.quadratic_energy(dz); }
  // Ellipsoid: the map from the unit ball onto it, {ellipsoid_map() y : |y| <= 1} (zero for a
  // tube).
  const Eigen::Matrix<double, 4, 3>& ellipsoid_map() const { return ellipsoid_map_; }

  // Points of the surface. Tube: a = position along the tube (the normal-form p1, or q1
  // for the unstable tube), b = angle around it. Ellipsoid: a in [0, pi] polar angle,
  // b azimuth, of a sphere mapped onto the ellipsoid.
  State surface_point(double a, double b) const;

  // The boundary's trace on a section (`points` samples of the closed curve). Throws
  // std::invalid_argument unless 3 <= points <= kMaxSamplePoints, and, naming the energy,
  // when a number of the trace is not finite (an energy too large or too small for the
  // model's scale).
  TwoDofSectionTrace trace(const SectionPlane& section, int points = 256) const;

  // The critical circle S^1_h: the periodic orbit {q1 = p1 = 0, H2 = h} of energy h
  // (conservative), or the initial conditions of energy h of the focus-type asymptotic
  // orbits, {k1 = k2 = 0, H2 = h} (dissipative; the same circle when uncoupled, tilted out
  // of {q1 = p1 = 0} when the damping couples the planes).
  std::vector<State> critical_circle(int points = 256) const;

  // Which side of the critical surface {q1 = p1} a state lies on: negative on the left
  // part (right-going transits start there), positive on the right part.
  double critical_side(const State& dz) const;

 private:
  TwoDofLinearization linearization_;
  SaddleNormalForm normal_form_;
  LinearClassifier classifier_;
  double energy_;
  BoundaryKind kind_;
  TubeBranch branch_;
  State functional_;
  Eigen::Matrix<double, 4, 3> ellipsoid_map_ = Eigen::Matrix<double, 4, 3>::Zero();
};

// On a section at linear energy h, the displacement with free coordinates (u, v) whose
// closed momentum solves H2 = h on the branch that moves towards the saddle (for a
// section through the saddle itself: towards increasing neck coordinate). Empty when no
// real root exists (energetically forbidden there).
std::optional<State> close_linear_energy(const TwoDofLinearization& linearization,
                                         const SectionPlane& section, double u, double v,
                                         double energy);

}  // namespace escape
