#pragma once
// The stable tube of a Lyapunov orbit (conservative systems, any N >= 2): W^s of the periodic
// orbit of energy h. For N = 2 its first backward crossing of a section is the boundary of the
// transit orbits of energy h on it (Zhong & Ross, sections 3.1 and 4.1: the nonlinear
// counterpart of the linear transition tube {q1 = 0, H2 = h}); for N > 2 it is one
// two-dimensional tube inside the energy surface (the orbits that approach this one periodic
// orbit; the transit boundary is the stable manifold of the whole centre manifold), its cut of
// a section a closed curve in the 2N - 2 free coordinates.
//
// Method. The monodromy matrix Phi(T) of the orbit at z0 has the multipliers lambda_u, 1, 1,
// 1 / lambda_u (and the other centre modes' pairs for N > 2); its eigenvector v_s for
// 1 / lambda_u is the stable direction at z0. It is
// globalized by carrying it along the orbit with the state transition matrix, backward in
// time (phase phi: the orbit point z(-phi), phi in [0, T)): backward, v_s is the growing
// direction, so the propagation is numerically stable. At each phase the start point is
// z(-phi) + sigma eps v_s / |v_s| with sigma choosing the branch that approaches the orbit
// from the left (neck coordinate q1 - p1 < 0 of the normal form) or the right, moved back onto
// the energy
// surface H = H(z0) by one gradient step (its energy error is O(eps^2) since
// grad H . v_s = 0). The start is integrated backward to its first crossing of the
// section's plane; the crossing's free coordinates are a point of the trace. The error of
// the linear local manifold (O(eps^2) off W^s) is contracted by 1 / lambda_u per
// revolution on the way back, so the trace does not depend on eps (tests: eps and eps / 4).
//
// The section is {q_c = q_c* + d} (SectionChoice: c a position coordinate, d the displacement
// from the saddle), crossed in either direction; a crossing's point is its free coordinates
// as displacements from the saddle, the other positions then their momenta (SectionTrace's
// order: (dy, dpy) for a section in x of a 2-DOF model).
//
// trace_on_rays (N = 2: two free coordinates) solves, for each ray of a reference ellipse (the
// same rays as bisection_boundary: angle theta in the ellipse's normalized coordinates), for
// the phase whose crossing lies on the ray (TOMS 748 in the phase, bracketed by the coarse
// trace), so the two methods can be compared point by point.
//
// On a TwoDofSystem the flights run on the fixed-size 2-DOF types, on any other system on
// dynamic ones.

#include <optional>
#include <string>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/ellipse.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/manifolds/lyapunov_orbit.hpp"

namespace escape {

enum class TubeSide { kLeft, kRight };

struct StableTubeOptions {
  // eps, Euclidean in the state. The flights' integration error (relative tolerance times
  // |z|, e.g. |z| ~ 1 at the PCR3BP's L1) is amplified like the displacement itself, so the
  // trace's noise is ~ tolerance |z| / eps: eps = 1e-5 with Fehlberg 8 at 1e-13 keeps it
  // below 1e-9, while the O(eps^2) error of the linear local manifold is contracted by
  // 1 / lambda_u per revolution on the way back.
  double displacement = 1e-5;
  int orbit_points = 64;  // phases of the coarse trace (and of the globalized v_s)
  TubeSide side = TubeSide::kLeft;
  double time_limit_periods = 40.0;  // longest backward flight to the section, in periods
  double phase_tolerance = 1e-13;    // ray solves: bracket width in phase / T
  int max_ray_iterations = 80;
  // Backward flights and the globalization (Fehlberg 8 at 1e-13, as the orbit itself).
  FlowOptions flow = LyapunovOrbitOptions::default_flow();

  bool IsValid(std::string* error) const;
};

struct TubePoint {
  bool ok = false;
  std::string failure;  // why there is no crossing
  double phase = 0.0;   // phi: the start lies near z(-phi) of the orbit
  Eigen::VectorXd start;
  Eigen::VectorXd crossing;  // on the section (a state, not dz)
  Eigen::VectorXd point;     // free coordinates (displacements), 2N - 2
  double flight_time = 0.0;  // backward time to the crossing (> 0)
  double angle = 0.0;        // trace_on_rays: the ray's angle (else the point's angle, or 0)
  int integrations = 0;
};

struct StableTubeSummary {
  int points = 0;
  int points_ok = 0;
  long integrations = 0;
  double max_angle_error = 0.0;  // trace_on_rays: max |angle - ray angle| (radians)
  double wall_seconds = 0.0;

  std::string BriefReport() const;
};

struct StableTubeTrace {
  std::vector<TubePoint> points;
  StableTubeSummary summary;

  // The points of the successful crossings, in order.
  std::vector<Eigen::VectorXd> curve() const;
};

class StableTube {
 public:
  // Throws std::invalid_argument for invalid options, a non-conservative system, an orbit or
  // saddle of another dimension than the system, or an orbit whose monodromy has no real
  // multiplier pair lambda_u > 1 > 1 / lambda_u. The system must outlive the tube.
  StableTube(const DynamicalSystem& system, const Saddle& saddle, const LyapunovOrbit& orbit,
             const StableTubeOptions& options = {});

  const LyapunovOrbit& orbit() const { return orbit_; }
  double stable_multiplier() const { return stable_multiplier_; }
  // The globalized stable directions (unit) at the orbit points z(-phi_k),
  // phi_k = k T / orbit_points, and those points.
  const std::vector<double>& phases() const { return phases_; }
  const std::vector<Eigen::VectorXd>& orbit_states() const { return states_; }
  const std::vector<Eigen::VectorXd>& stable_directions() const { return directions_; }

  // The orbit point z(-phi) and the unit stable direction there, phi in [0, T].
  std::pair<Eigen::VectorXd, Eigen::VectorXd> at(double phase) const;
  // The start point of phase phi (energy-corrected) and its first backward crossing. Throws
  // std::invalid_argument for a section coordinate that is not a position coordinate.
  TubePoint point_at_phase(double phase, const SectionChoice& section) const;
  // orbit_points crossings at the phases phi_k.
  StableTubeTrace trace(const SectionChoice& section) const;
  // One crossing on each of `rays` rays (angles 2 pi k / rays) from `center` (default the
  // reference's centre) in the reference's normalized coordinates. N = 2 only (throws
  // std::invalid_argument naming N otherwise).
  StableTubeTrace trace_on_rays(const SectionChoice& section, const Ellipse2& reference, int rays,
                                const std::optional<Eigen::Vector2d>& center = std::nullopt) const;

 private:
  const DynamicalSystem& system_;
  Eigen::VectorXd saddle_state_;
  Eigen::MatrixXd to_normal_;  // C^-1
  LyapunovOrbit orbit_;
  StableTubeOptions options_;
  double stable_multiplier_ = 0.0;
  std::vector<double> phases_;
  std::vector<Eigen::VectorXd> states_;
  std::vector<Eigen::VectorXd> directions_;
  int globalization_integrations_ = 0;
};

}  // namespace escape
