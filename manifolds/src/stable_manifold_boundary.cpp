#include "escape/manifolds/stable_manifold_boundary.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

#include "escape/core/cancellation.hpp"
#include "escape/core/format.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/manifolds/boundary_limits.hpp"
#include "escape/manifolds/stable_manifold_parameterization.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"
#include "stable_subspace_chart.hpp"
#include "manifold_refinement.hpp"
#include "parallel_for.hpp"
#include "planar_transit.hpp"

namespace escape {
namespace {

constexpr double kPi = std::numbers::pi;
// kAuto refines the ray shots when the start point's flight contracts the start surface's
// error by less than exp(-10).
constexpr double kAutoRefineRates = 10.0;

// The 2-DOF method runs on a planar problem (transit_problem.hpp).
const PlanarTransit& planar_of(const TransitProblem& problem) {
  return detail::require_planar_form(problem,
                                     "the 2-DOF stable-manifold method (ManifoldBoundaryOptions)");
}

double wrap_angle(double x) {
  return std::remainder(x, 2.0 * kPi);
}

// The energy and angle residuals of a point P of the section and their derivatives along
// the columns of dP: r1 = E(P) - h, r2 = angle(w(P)) - theta (wrapped), w the normalized
// reference coordinates. The angle residual is the polar angle of w minus theta: unlike a
// cross product it has no spurious root on the opposite ray and stays informative far away.
template <int Columns>
struct SectionResiduals {
  Eigen::Vector2d residual;
  Eigen::Matrix<double, 2, Columns> jacobian;
  Eigen::Vector2d w;
  Eigen::Matrix<double, 2, Columns> dw;
};

template <int Columns>
SectionResiduals<Columns> section_residuals(const TransitProblem& problem,
                                            const Eigen::Matrix2d& normalize, const State& P,
                                            const Eigen::Matrix<double, 4, Columns>& dP,
                                            double theta) {
  const EnergySection& section = problem.energy_section();
  const TwoDofSaddle& saddle = planar_of(problem).saddle();
  const SectionPlane& plane = section.plane();
  const State dz = P - saddle.state();
  const State gradient = section.mode() == EnergyMode::kQuadratic
                             ? State(saddle.linearization.hessian * dz)
                             : planar_of(problem).system().hamiltonian_gradient(P);
  SectionResiduals<Columns> out;
  out.w = normalize *
          (Eigen::Vector2d(dz[plane.u], dz[plane.v]) - planar_of(problem).reference().center);
  out.dw.row(0) = dP.row(plane.u);
  out.dw.row(1) = dP.row(plane.v);
  out.dw = normalize * out.dw;
  const Eigen::Vector2d& w = out.w;
  out.residual[0] = section.energy_of(P) - section.energy();
  out.residual[1] = wrap_angle(std::atan2(w[1], w[0]) - theta);
  out.jacobian.row(0) = gradient.transpose() * dP;
  out.jacobian.row(1) = (w[0] * out.dw.row(1) - w[1] * out.dw.row(0)) / w.squaredNorm();
  return out;
}

using RefineSeed = detail::RefineSeed<Eigen::Vector2d>;

struct Shot {
  bool ok = false;
  std::string failure;
  State P = State::Zero();
  double flight_time = 0.0;
  Eigen::Vector2d residual = Eigen::Vector2d::Zero();
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();
  double along_ray = 0.0;  // |w|: the distance from the reference centre, must be > 0
  Eigen::Vector2d w = Eigen::Vector2d::Zero();   // P in normalized reference coordinates
  Eigen::Matrix2d dw = Eigen::Matrix2d::Zero();  // its derivative in the unknowns
  Eigen::Matrix<double, 4, 2> dP = Eigen::Matrix<double, 4, 2>::Zero();
  double refinement = 0.0;         // |last Newton correction of u| / |sigma - z*| (refined shots)
  std::optional<RefineSeed> seed;  // refined shots
};

// Everything fixed during one boundary computation.
class Shooter {
 public:
  Shooter(const TransitProblem& problem, const ManifoldBoundaryOptions& options,
          const StableManifoldParameterization* parameterization = nullptr)
      : problem_(problem),
        system_(planar_of(problem).system()),
        saddle_(planar_of(problem).saddle()),
        section_(problem.energy_section()),
        reference_(planar_of(problem).reference()),
        chart_(chart(problem, options)) {
    const TwoDofDampedSpectrum& damped = saddle_.normal_form.damped;
    tau_ = chart_.forward_time();
    time_limit_ = options.time_limit > 0.0 ? options.time_limit : 4.0 * tau_ + 20.0 / damped.beta2;
    flow_ = options.flow;
    coarse_flow_ = flow_;
    coarse_flow_.relative_tolerance = std::max(flow_.relative_tolerance, 1e-9);
    coarse_flow_.absolute_tolerance = std::max(flow_.absolute_tolerance, 1e-11);
    refine_step_ = 3.0 / damped.beta1;
    refine_stages_ = std::max(1, static_cast<int>(std::ceil(options.refine_rates / 3.0)));

    if (options.start_order == 2) graph_ = chart_.quadratic_graph(system_);
    // The section within y-space: g . y = c.
    const SectionPlane& plane = section_.plane();
    const StableSubspaceChart::Frame frame = chart_.frame(plane.coordinate);
    const double offset = plane.displacement / frame.pole_extent;
    if (!(std::abs(offset) < 1.0)) {
      throw std::invalid_argument(
          "stable_manifold_boundary: the linear ellipsoid does not reach "
          "the section (no linear trace to start from)");
    }
    pole_ = frame.pole;
    polar_ = std::acos(offset);  // the linear trace is the latitude a = polar_
    e1_ = frame.e1;
    e2_ = frame.e2;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> shape(reference_.shape);
    normalize_ = shape.operatorSqrt();
    unnormalize_ = shape.operatorInverseSqrt();
    start_on_parameterization(problem, options, parameterization);
  }

  // The distance to W^s the parameterization's error estimate must stay below.

  bool on_parameterization() const { return parameterization_ != nullptr; }

  double forward_time() const { return tau_; }

  // Unknowns (b, s) of the linear trace point on the ray theta: the Newton start.
  Eigen::Vector2d linear_guess(double theta) const {
    const Eigen::Vector2d uv =
        reference_.center + unnormalize_ * Eigen::Vector2d(std::cos(theta), std::sin(theta));
    const auto dz = close_linear_energy(saddle_.linearization, section_.plane(), uv[0], uv[1],
                                        section_.energy());
    if (!dz)
      throw std::invalid_argument("stable_manifold_boundary: the reference is not reachable");
    const Eigen::Vector3d y = (chart_.unscaling() * chart_.basis().transpose() * *dz).normalized();
    return {std::atan2(y.dot(e2_), y.dot(e1_)), 1.0};
  }

  // Unknowns x = (b, s): the start point is s exp(A tau) q(a0, b), the linear trace point
  // of azimuth b on the ellipsoid of energy s^2 h carried forward.
  Shot shoot(const Eigen::Vector2d& x, double theta, long* integrations,
             long* refinements = nullptr, const RefineSeed* seed = nullptr) const {
    const double a = polar_, b = x[0], scale = x[1];
    const Eigen::Vector3d ring = std::cos(b) * e1_ + std::sin(b) * e2_;
    const Eigen::Vector3d y = std::cos(a) * pole_ + std::sin(a) * ring;
    const Eigen::Vector3d dy_db = std::sin(a) * (-std::sin(b) * e1_ + std::cos(b) * e2_);
    // The linear stable part x and, at order 2, the unstable coordinate of W^s over it.
    const State linear = scale * chart_.to_start() * y;
    const Eigen::Vector3d c = chart_.basis().transpose() * linear;
    State sigma = saddle_.state() + linear + 0.5 * c.dot(graph_ * c) * chart_.unstable();
    TangentMatrix tangents(4, 2);
    tangents.col(0) = scale * chart_.to_start() * dy_db;
    tangents.col(1) = chart_.to_start() * y;
    for (int k = 0; k < 2; ++k) {
      tangents.col(k) +=
          c.dot(graph_ * (chart_.basis().transpose() * tangents.col(k))) * chart_.unstable();
    }
    if (parameterization_ != nullptr) {
      // On K: the start point lies on W^s to the parameterization's error.
      Eigen::Matrix<double, kStateDimension, 3> dk;
      sigma = parameterization_->point(parameterization_->linear_coordinates(linear), &dk);
      tangents.col(0) =
          dk * parameterization_->linear_coordinates(State(scale * chart_.to_start() * dy_db));
      tangents.col(1) = dk * parameterization_->linear_coordinates(State(chart_.to_start() * y));
    }
    Shot shot;
    if (refinements != nullptr && parameterization_ == nullptr &&
        !refine_onto_manifold(sigma, tangents, x, seed, refinements, &shot)) {
      return shot;
    }

    const SectionPlane& plane = section_.plane();
    const int i = plane.coordinate;
    const double target = saddle_.state()[i] + plane.displacement;
    // A guard ends shots that miss the section and run away (their residuals are useless).
    const double guard = 10.0 * std::abs(plane.displacement);
    const State& eq = saddle_.state();
    const std::vector<TwoDofFlowEvent> events = {
        {"section", [i, target](double, const State& z) { return z[i] - target; },
         EventDirection::kAny, true},
        {"escape guard",
         [guard, eq](double, const State& z) { return (z - eq).head<2>().norm() - guard; },
         EventDirection::kIncreasing, true}};
    ++*integrations;
    const TwoDofVariationalResult r =
        integrate_variational(system_, sigma, tangents, 0.0, -time_limit_, events, flow_);
    if (r.flow.stop != FlowStop::kTerminalEvent || r.flow.events.back().index != 0) {
      shot.failure = "the backward orbit did not reach the section: " + r.flow.message;
      return shot;
    }
    shot.P = r.flow.events.back().z;
    shot.flight_time = -r.flow.events.back().t;
    const State f = system_.vector_field(shot.P);
    const TangentMatrix& v = r.tangents_at_events.back();
    // dP = V + f dT, with dT from staying on the section: (V + f dT)_i = 0.
    Eigen::Matrix<double, 4, 2> dP = v;
    dP += f * (-v.row(i) / f[i]);
    shot.dP = dP;

    const SectionResiduals<2> r2 = section_residuals(problem_, normalize_, shot.P, dP, theta);
    shot.residual = r2.residual;
    shot.jacobian = r2.jacobian;
    shot.along_ray = r2.w.norm();
    shot.w = r2.w;
    shot.dw = r2.dw;
    shot.ok = true;
    return shot;
  }

  // Refinement of a start point onto W^s (see ManifoldBoundaryOptions::refine_start;
  // manifold_refinement.hpp). A shot whose seed's prediction replaced the flight reports no
  // refinement.
  bool refine_onto_manifold(State& sigma, TangentMatrix& tangents, const Eigen::Vector2d& x,
                            const RefineSeed* seed, long* integrations, Shot* shot) const {
    const detail::RefinementChart<TwoDofSystem, State, StableSubspaceChart::Basis, Eigen::Matrix3d>
        chart{system_,
              saddle_.state(),
              chart_.unstable(),
              saddle_.normal_form.damped.unstable_left,
              chart_.basis(),
              graph_,
              flow_,
              coarse_flow_,
              refine_step_,
              refine_stages_};
    const detail::Refinement<Eigen::Vector2d> r =
        detail::refine_onto_manifold(chart, sigma, tangents, x, seed, integrations);
    if (!r.ok) {
      shot->failure = r.failure;
      return false;
    }
    shot->refinement = r.flown ? r.seed.correction : 0.0;
    shot->seed = r.seed;
    return true;
  }

  // Whether the ray shots refine their start points: kAuto decides on the shortest flight
  // of the traced curve.
  bool refines(StartRefinement mode, double min_flight_time) const {
    const double beta1 = saddle_.normal_form.damped.beta1;
    if (parameterization_ != nullptr) return false;  // the start points are on W^s already
    return mode == StartRefinement::kOn ||
           (mode == StartRefinement::kAuto && beta1 * min_flight_time < kAutoRefineRates);
  }

  Eigen::Vector2d section_point(const State& P) const {
    const State dz = P - saddle_.state();
    return {dz[section_.plane().u], dz[section_.plane().v]};
  }

 private:
  // K replaces the quadratic graph (and the refinement) where it is trusted on the whole
  // start surface (scales up to 2).
  void start_on_parameterization(const TransitProblem& problem,
                                 const ManifoldBoundaryOptions& options,
                                 const StableManifoldParameterization* parameterization) {
    if (parameterization == nullptr) return;
    double fast = 0.0, focus = 0.0;
    for (int k = 0; k < 64; ++k) {
      const double b = 2.0 * kPi * k / 64.0;
      for (double a : {0.0, 0.5 * kPi, kPi, polar_}) {
        const Eigen::Vector3d y =
            std::cos(a) * pole_ + std::sin(a) * (std::cos(b) * e1_ + std::sin(b) * e2_);
        const Eigen::Vector3d c =
            parameterization->linear_coordinates(State(2.0 * chart_.to_start() * y));
        fast = std::max(fast, std::abs(c[0]));
        focus = std::max(focus, c.tail<2>().norm());
      }
    }
    if (parameterization->cylinder_error_bound(system_, fast, focus) <=
        parameterization_trust_distance(problem, options)) {
      parameterization_ = parameterization;
    }
  }

  // The chart of E^s at energy h with the forward time of the options (default 14 / beta1).
  static StableSubspaceChart chart(const TransitProblem& problem,
                                   const ManifoldBoundaryOptions& options) {
    const TwoDofDampedSpectrum& damped = planar_of(problem).saddle().normal_form.damped;
    const double tau = options.forward_time > 0.0 ? options.forward_time : 14.0 / damped.beta1;
    try {
      return StableSubspaceChart(planar_of(problem).saddle(), problem.energy(), tau);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("stable_manifold_boundary: ") + e.what());
    }
  }

  const TransitProblem& problem_;
  const TwoDofSystem& system_;
  const TwoDofSaddle& saddle_;
  const EnergySection& section_;
  const Ellipse2& reference_;
  StableSubspaceChart chart_;
  FlowOptions flow_;
  FlowOptions coarse_flow_;  // the refinement's early stages
  double tau_ = 0.0;
  double time_limit_ = 0.0;
  double refine_step_ = 0.0;
  int refine_stages_ = 0;
  double polar_ = 0.0;
  Eigen::Matrix3d graph_ = Eigen::Matrix3d::Zero();  // G: n . dz = c^T G c / 2 on W^s
  Eigen::Vector3d pole_, e1_, e2_;
  Eigen::Matrix2d normalize_, unnormalize_;
  const StableManifoldParameterization* parameterization_ = nullptr;  // the start surface, if
};

// The boundary solved on K without flights: a point K(s) of the section with E = h on the
// ray theta, by Newton in s in R^3 on
//   (K_i(s) - target) / |d| = 0,   (E(K(s)) - h) / h = 0,   angle(w(K(s))) - theta = 0,
// with DK exact. The orbit of K(s) is K(phi_R^t(s)), so "the backward flight's first
// crossing" (the point's forward orbit does not come back to the section) is checked on
// phi_R, and the start is the first backward crossing of the orbit of the linear trace
// point of ray 0, carried forward until it can no longer reach the section.
class ChartSolver {
 public:
  struct Solution {
    bool ok = false;
    std::string failure;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    State P = State::Zero();
    int iterations = 0;
    Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  };

  ChartSolver(const TransitProblem& problem, const StableManifoldParameterization& k,
              const ManifoldBoundaryOptions& options)
      : problem_(problem),
        system_(planar_of(problem).system()),
        saddle_(planar_of(problem).saddle()),
        section_(problem.energy_section()),
        reference_(planar_of(problem).reference()),
        k_(k),
        tolerance_(options.tolerance),
        max_iterations_(2 * options.max_newton_iterations) {
    const SectionPlane& plane = section_.plane();
    i_ = plane.coordinate;
    d_ = plane.displacement;
    target_ = saddle_.state()[i_] + d_;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> shape(reference_.shape);
    normalize_ = shape.operatorSqrt();
    unnormalize_ = shape.operatorInverseSqrt();
    // The section's linear reach over |s1| <= a, |(s2, s3)| <= b is reach_ . (a, b).
    const auto& b = k_.linear_part();
    reach_ = Eigen::Vector2d(std::abs(b(i_, 0)), Eigen::Vector2d(b(i_, 1), b(i_, 2)).norm());
    const Eigen::Matrix3d& lambda = k_.linear_dynamics();
    const double omega = std::abs(lambda(1, 2));
    const double fastest = std::max({-lambda(0, 0), -lambda(1, 1), -lambda(2, 2)});
    step_ = 0.5 / fastest;
    if (omega > 0.0) step_ = std::min(step_, 2.0 * kPi / omega / 24.0);
    forward_ = k_.linear_flow(step_);
  }

  // s of the linear trace point on the ray theta.
  std::optional<Eigen::Vector3d> linear_guess(double theta) const {
    const Eigen::Vector2d uv =
        reference_.center + unnormalize_ * Eigen::Vector2d(std::cos(theta), std::sin(theta));
    const auto dz = close_linear_energy(saddle_.linearization, section_.plane(), uv[0], uv[1],
                                        section_.energy());
    if (!dz) return std::nullopt;
    return k_.linear_coordinates(*dz);
  }

  double image_angle(const State& P) const {
    return section_residuals<1>(problem_, normalize_, P, Eigen::Matrix<double, 4, 1>::Zero(), 0.0)
        .residual[1];
  }

  // Newton in s from `guess` for the ray theta.
  Solution solve(double theta, const Eigen::Vector3d& guess) const {
    Solution out;
    out.s = guess;
    const double h = section_.energy();
    // The first steps on K truncated at a low degree (cheaper), the last ones on all of K.
    int degree = std::min(kLowDegree, k_.order());
    for (; out.iterations < max_iterations_; ++out.iterations) {
      Eigen::Matrix<double, kStateDimension, 3> dk;
      const State z = k_.point(out.s, &dk, degree);
      const SectionResiduals<3> r = section_residuals(problem_, normalize_, z, dk, theta);
      out.residual =
          Eigen::Vector3d((z[i_] - target_) / std::abs(d_), r.residual[0] / h, r.residual[1]);
      Eigen::Matrix3d jacobian;
      jacobian.row(0) = dk.row(i_) / std::abs(d_);
      jacobian.row(1) = r.jacobian.row(0) / h;
      jacobian.row(2) = r.jacobian.row(1);
      const double r2 = r.w.squaredNorm();
      Eigen::Vector3d step = -jacobian.fullPivLu().solve(out.residual);
      if (!step.allFinite() || !(r2 > 0.0)) {
        out.failure = "singular Jacobian on the parameterization";
        return out;
      }
      const double largest = out.residual.cwiseAbs().maxCoeff();
      if (degree < k_.order() && largest <= kSwitchResidual) {
        out.s += step;
        degree = k_.order();
        continue;
      }
      if (degree == k_.order() && largest <= tolerance_) {
        // The residual after this step is second order in it: take it without checking.
        out.s += step;
        out.P = k_.point(out.s);
        out.ok = true;
        ++out.iterations;
        return out;
      }
      const double length = step.norm();
      if (length > 0.2) step *= 0.2 / length;  // stay in the Newton basin
      out.s += step;
    }
    out.failure = "Newton on the parameterization did not converge: residuals " +
                  format_number(out.residual[0]) + ", " + format_number(out.residual[1]) + ", " +
                  format_number(out.residual[2]);
    return out;
  }

  // Whether K(s) is the last crossing of its orbit: the orbit moves to the saddle's side
  // and stays there as long as it can reach the section (the orbit of R by its linear
  // part; the resonant terms only bend it by the small coefficients they carry).
  bool last_crossing(const Eigen::Vector3d& s, const State& P) const {
    const double side = d_ < 0.0 ? 1.0 : -1.0;  // sign of z_i - target on the saddle's side
    if (!(side * system_.vector_field(P)[i_] > 0.0)) return false;
    Eigen::Vector3d x = s;
    for (int k = 0; k < kMaxSamples; ++k) {
      if (!can_reach(x)) return true;
      x = forward_ * x;
      if (!(side * (k_.component(x, i_, kLowDegree) - target_) > 0.0)) return false;
    }
    return false;  // not decided within the samples: left to the flights
  }

  // The start: the linear trace point of ray 0, carried forward along phi_R until it can no
  // longer reach the section; its orbit's last crossing (or itself).
  std::optional<Eigen::Vector3d> last_crossing_of_orbit(const Eigen::Vector3d& s) const {
    const double side = d_ < 0.0 ? 1.0 : -1.0;
    Eigen::Vector3d x = s, before = s;
    bool crossed = false;
    for (int k = 0; k < kMaxSamples && can_reach(x); ++k) {
      const Eigen::Vector3d next = forward_ * x;
      const double a = side * (k_.component(x, i_, kLowDegree) - target_);
      const double b = side * (k_.component(next, i_, kLowDegree) - target_);
      if (a <= 0.0 && b > 0.0) {
        before = x;
        crossed = true;
      }
      x = next;
    }
    if (!crossed) return s;
    // Bisection in time on the step that crosses onto the saddle's side.
    double lo = 0.0, hi = step_;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      const double g =
          side * (k_.component(k_.linear_flow(mid) * before, i_, k_.order()) - target_);
      (g > 0.0 ? hi : lo) = mid;
    }
    return Eigen::Vector3d(k_.linear_flow(hi) * before);
  }

 private:
  static constexpr int kMaxSamples = 4000;
  // Newton's first steps, and the side of the section along an orbit, on K truncated at
  // this degree; Newton moves to all of K below kSwitchResidual.
  static constexpr int kLowDegree = 10;
  static constexpr double kSwitchResidual = 1e-5;

  // Whether the linear part of K can still reach the section from the cylinder of x (with a
  // margin of 2 for the nonlinear terms).
  bool can_reach(const Eigen::Vector3d& x) const {
    return 2.0 * reach_.dot(Eigen::Vector2d(std::abs(x[0]), x.tail<2>().norm())) >= std::abs(d_);
  }

  const TransitProblem& problem_;
  const TwoDofSystem& system_;
  const TwoDofSaddle& saddle_;
  const EnergySection& section_;
  const Ellipse2& reference_;
  const StableManifoldParameterization& k_;
  double tolerance_;
  int max_iterations_;
  int i_ = 0;
  double d_ = 0.0, target_ = 0.0;
  Eigen::Matrix2d normalize_, unnormalize_;
  Eigen::Vector2d reach_;
  double step_ = 0.0;
  Eigen::Matrix3d forward_;
};

bool converged(const Shot& s, double h, double tolerance) {
  return s.ok && std::abs(s.residual[0]) <= tolerance * h && std::abs(s.residual[1]) <= tolerance &&
         s.along_ray > 0.0;
}

bool energy_converged(const Shot& s, double h, double tolerance) {
  return s.ok && std::abs(s.residual[0]) <= tolerance * h && s.along_ray > 0.0;
}

// A point of the traced curve r1(b, s) = 0.
struct TracePoint {
  Eigen::Vector2d y;        // (b, s)
  Eigen::Vector2d tangent;  // unit, in the direction of travel
  double phi = 0.0;         // polar angle of the image about the reference centre, unwrapped
  double dphi = 0.0;        // d phi / d arclength
  double polar = 0.0;       // phi wrapped, as the shot measured it
  Eigen::Vector2d w;        // the image in normalized reference coordinates
  double speed = 0.0;       // |dw / d arclength|
};

// Shot at theta = 0: residual[1] is then the image's polar angle, jacobian.row(1) its
// gradient. The tangent of r1 = 0 is orthogonal to grad r1, oriented along `previous`
// (or, at the start, so that the image turns counterclockwise).
TracePoint trace_point(const Eigen::Vector2d& y, const Shot& shot, const Eigen::Vector2d* previous,
                       double phi) {
  TracePoint p;
  p.y = y;
  p.tangent = Eigen::Vector2d(shot.jacobian(0, 1), -shot.jacobian(0, 0)).normalized();
  if (previous != nullptr ? p.tangent.dot(*previous) < 0.0
                          : shot.jacobian.row(1).dot(p.tangent) < 0.0) {
    p.tangent = -p.tangent;
  }
  p.dphi = shot.jacobian.row(1).dot(p.tangent);
  p.w = shot.w;
  p.speed = (shot.dw * p.tangent).norm();
  p.polar = shot.residual[1];
  p.phi = phi;
  return p;
}

// The first point on the curve: for a fixed azimuth b, r1 grows with the scale s, so a
// safeguarded scalar Newton iteration in s from s = 1 finds it; azimuths are tried in turn.
// *last_failure: why the last failed shot failed.
std::optional<std::pair<Eigen::Vector2d, Shot>> find_start(const Shooter& shooter, double h,
                                                           const ManifoldBoundaryOptions& options,
                                                           ManifoldBoundarySummary& summary,
                                                           std::string* last_failure) {
  constexpr int kAzimuths = 8;
  const double linear = shooter.linear_guess(0.0)[0];
  summary.linear_azimuth = linear;
  // The guess first (attempt -1), then the linear azimuth and 7 others at s = 1.
  for (int attempt = options.start_guess ? -1 : 0; attempt < kAzimuths; ++attempt) {
    throw_if_cancelled();
    ++summary.start_attempts;
    Eigen::Vector2d y = attempt < 0
                            ? *options.start_guess
                            : Eigen::Vector2d(linear + 2.0 * kPi * attempt / kAzimuths, 1.0);
    if (!(y[1] > 0.0) || !y.allFinite()) continue;
    for (int iteration = 0; iteration < 2 * options.max_newton_iterations; ++iteration) {
      const Shot shot = shooter.shoot(y, 0.0, &summary.integrations);
      ++summary.start_iterations;
      if (!shot.ok) {
        *last_failure = shot.failure;
        break;
      }
      if (energy_converged(shot, h, options.tolerance)) {
        summary.start_azimuth = y[0];
        summary.start_scale = y[1];
        summary.started_from_guess = attempt < 0;
        return std::make_pair(y, shot);
      }
      const double slope = shot.jacobian(0, 1);
      double step = slope > 0.0 ? -shot.residual[0] / slope : -0.3 * y[1];
      if (!(slope > 0.0) && shot.residual[0] < 0.0) step = -step;
      if (!std::isfinite(step)) break;
      y[1] += std::clamp(step, -0.5 * y[1], 0.5 * y[1]);  // s stays positive
    }
  }
  return std::nullopt;
}

// Pseudo-arclength continuation of r1 = 0 from `start` until the image has turned once
// around the reference centre. Returns the trace points; summary.trace_stop says why it
// ended (kClosed when it went around).
std::vector<TracePoint> trace_curve(const Shooter& shooter, double h,
                                    const std::pair<Eigen::Vector2d, Shot>& start,
                                    const ManifoldBoundaryOptions& options,
                                    ManifoldBoundarySummary& summary) {
  const double max_turn = 2.0 * kPi / options.trace_points;
  // The trace only predicts the rays' Newton iterations: solving it to the rays' tolerance
  // costs iterations, and near the integration's noise floor (|E - h| ~ 1e-12 h) stalls it.
  const double trace_tolerance = std::max(options.tolerance, options.trace_tolerance);
  std::vector<TracePoint> trace{trace_point(start.first, start.second, nullptr, 0.0)};
  summary.trace_min_flight_time = start.second.flight_time;
  trace.front().phi = start.second.residual[1];
  if (!(trace.front().speed > 0.0)) {
    summary.trace_stop = ManifoldTraceStop::kImageStands;
    summary.trace_message = "the image does not move along the curve at the start";
    return trace;
  }
  // The curve is complete when its image has covered every angle about the reference
  // centre: usually it turns once around, but where the start surface meets some orbits of
  // W^s twice (strong damping with rotation) the image runs back and forth along the
  // boundary before it has covered it.
  double phi_min = trace.front().phi, phi_max = trace.front().phi;
  // Steps are limited both in the turn about the centre and in the image's chord (in
  // normalized coordinates, where the linear trace is the unit circle), so that the curve
  // is resolved even where it turns back in angle.
  double step = 0.5 * max_turn / trace.front().speed;
  const double min_step = 1e-9 * step;
  while (phi_max - phi_min < 2.0 * kPi) {
    throw_if_cancelled();
    if (summary.trace_steps + summary.trace_rejected >= options.max_trace_steps) {
      summary.trace_stop = ManifoldTraceStop::kMaxSteps;
      summary.trace_message = "max trace steps (" + format_number(options.max_trace_steps) + ")";
      return trace;
    }
    const TracePoint& last = trace.back();
    const Eigen::Vector2d predicted = last.y + step * last.tangent;
    Eigen::Vector2d y = predicted;
    Shot shot;
    bool ok = false;
    int iterations = 0;
    for (; iterations < options.max_newton_iterations; ++iterations) {
      shot = shooter.shoot(y, 0.0, &summary.integrations);
      if (!shot.ok || !(y[1] > 0.0)) break;
      if (energy_converged(shot, h, trace_tolerance)) {
        ok = true;
        break;
      }
      Eigen::Matrix2d j;
      j.row(0) = shot.jacobian.row(0);
      j.row(1) = last.tangent.transpose();
      const Eigen::Vector2d g(shot.residual[0], last.tangent.dot(y - predicted));
      const Eigen::Vector2d d = -j.fullPivLu().solve(g);
      if (!d.allFinite() || d.norm() > 0.5 * step + 1e-3) break;  // leaving the basin
      y += d;
    }
    double turn = 0.0;
    if (ok) turn = wrap_angle(shot.residual[1] - last.polar);
    const double chord = ok ? (shot.w - last.w).norm() : 0.0;
    if (!ok || std::abs(turn) > 1.5 * max_turn || chord > 1.5 * max_turn) {
      ++summary.trace_rejected;
      step *= 0.5;
      if (step < min_step) {
        summary.trace_stop = ManifoldTraceStop::kStepTooSmall;
        summary.trace_message = "step size below minimum at image angle " + format_number(last.phi);
        return trace;
      }
      continue;
    }
    ++summary.trace_steps;
    summary.trace_min_flight_time = std::min(summary.trace_min_flight_time, shot.flight_time);
    trace.push_back(trace_point(y, shot, &last.tangent, last.phi + turn));
    phi_min = std::min(phi_min, trace.back().phi);
    phi_max = std::max(phi_max, trace.back().phi);
    const TracePoint& next = trace.back();
    if (iterations <= 2) step *= 1.5;
    if (iterations >= 5) step *= 0.6;
    step = std::min(step, max_turn / std::max(std::abs(next.dphi), next.speed));
  }
  summary.trace_stop = ManifoldTraceStop::kClosed;
  summary.trace_message = "closed";
  return trace;
}

// (b, s) on the ray of image angle theta, interpolated on the trace (cubic Hermite in phi)
// between the first two consecutive trace points whose image angles bracket theta (modulo
// 2 pi; the image may run backwards along the boundary, see trace_curve).
Eigen::Vector2d ray_predictor(const std::vector<TracePoint>& trace, double theta) {
  std::size_t i = 0;
  double phi = theta;
  for (; i + 1 < trace.size(); ++i) {
    const double lo = std::min(trace[i].phi, trace[i + 1].phi);
    const double hi = std::max(trace[i].phi, trace[i + 1].phi);
    phi = theta + 2.0 * kPi * std::ceil((lo - theta) / (2.0 * kPi));  // the first >= lo
    if (phi <= hi) break;
  }
  if (i + 1 >= trace.size()) return trace.back().y;  // not covered (the trace is closed)
  const TracePoint& a = trace[i];
  const TracePoint& c = trace[i + 1];
  const double width = c.phi - a.phi;
  if (width == 0.0) return a.y;
  const double u = std::clamp((phi - a.phi) / width, 0.0, 1.0);
  // Hermite needs d phi / d arclength of the segment's sign at both ends (no turn inside).
  if (!(a.dphi * width > 0.0) || !(c.dphi * width > 0.0)) return a.y + u * (c.y - a.y);
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
  const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  return h00 * a.y + h10 * width * a.tangent / a.dphi + h01 * c.y +
         h11 * width * c.tangent / c.dphi;
}

// One ray as it is solved: its boundary point and its details.
struct RaySolve {
  double angle = 0.0;
  bool ok = false;
  std::string failure;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  State state = State::Zero();
  ManifoldRay details;
};

// Newton on (r1, angle - theta) for the ray of ray.angle, from the trace's predictor.
void solve_ray(const Shooter& shooter, const std::vector<TracePoint>& trace,
               const ManifoldBoundaryOptions& options, double h, RaySolve& ray, long* integrations,
               long* refinements) {
  RaySolve& point = ray;
  ManifoldRay& d = ray.details;
  Eigen::Vector2d y = ray_predictor(trace, point.angle);
  Shot shot;
  for (int iteration = 0; iteration < options.max_newton_iterations; ++iteration) {
    const std::optional<RefineSeed> seed = shot.seed;
    shot = shooter.shoot(y, point.angle, integrations, refinements, seed ? &*seed : nullptr);
    ++d.newton_iterations;
    if (!shot.ok) {
      point.failure = shot.failure;
      break;
    }
    if (converged(shot, h, options.tolerance)) {
      point.ok = true;
      break;
    }
    Eigen::Vector2d step = -shot.jacobian.fullPivLu().solve(shot.residual);
    if (!step.allFinite()) {
      point.failure = "singular shooting Jacobian";
      break;
    }
    const double length = step.norm();
    if (options.linear_final_step && length <= 0.1 * std::sqrt(options.tolerance)) {
      // The residual after this step is second order in it (below the tolerance): take
      // the step on the shot's own sensitivities instead of shooting again.
      y += step;
      shot.P += shot.dP * step;
      point.ok = true;
      d.linear_final_step = true;
      d.final_step = length;
      break;
    }
    if (length > 0.3) step *= 0.3 / length;  // stay in the Newton basin
    y += step;
  }
  if (!point.ok && point.failure.empty()) {
    point.failure = "Newton did not converge: residuals " + format_number(shot.residual[0]) + ", " +
                    format_number(shot.residual[1]);
  }
  if (point.ok) {
    point.state = shot.P;
    point.point = shooter.section_point(shot.P);
    d.azimuth = y[0];
    d.scale = y[1];
    d.flight_time = shot.flight_time;
    d.energy_residual = shot.residual[0];
    d.refinement = shot.refinement;
    d.angle_residual = shot.residual[1];
  }
}

// The rays solved on K (ChartSolver) in order around the boundary from the one nearest the
// start, each from its predecessors' solutions; those it solves within the part of K that
// the error estimate trusts are done (pending = 0), the rest are left to the flights.
void solve_on_chart(const TransitProblem& problem, const StableManifoldParameterization& k,
                    const ManifoldBoundaryOptions& options, std::vector<RaySolve>& rays,
                    std::vector<char>& pending, ManifoldBoundarySummary& summary) {
  const ChartSolver chart(problem, k, options);
  const int n = options.points;
  const std::optional<Eigen::Vector3d> linear = chart.linear_guess(0.0);
  if (!linear) return;
  const std::optional<Eigen::Vector3d> start = chart.last_crossing_of_orbit(*linear);
  if (!start) return;
  const double a0 = chart.image_angle(k.point(*start));
  const int k0 = ((static_cast<int>(std::lround(a0 / (2.0 * kPi) * n)) % n) + n) % n;
  std::vector<ChartSolver::Solution> solutions(static_cast<std::size_t>(n));
  Eigen::Vector3d previous = *start, before = *start;
  int solved = 0;
  for (int j = 0; j < n; ++j) {
    const int r = (k0 + j) % n;
    const double theta = rays[static_cast<std::size_t>(r)].angle;
    auto attempt = [&](const Eigen::Vector3d& guess) {
      ChartSolver::Solution x = chart.solve(theta, guess);
      summary.chart_newton_iterations += x.iterations;
      if (x.ok && !chart.last_crossing(x.s, x.P)) {
        x.ok = false;
        x.failure = "the point on the parameterization is not its orbit's last crossing";
      }
      return x;
    };
    ChartSolver::Solution x =
        attempt(solved >= 2 ? Eigen::Vector3d(2.0 * previous - before) : previous);
    if (!x.ok && solved >= 2) x = attempt(previous);
    if (x.ok) {
      before = solved >= 1 ? previous : x.s;
      previous = x.s;
      ++solved;
    }
    solutions[static_cast<std::size_t>(r)] = x;
  }
  if (solved == 0) return;
  // Trust: the error estimate over cylinders |s1| <= a, |(s2, s3)| <= b covering the
  // solutions, the largest first, then those of the solutions with smaller |s1|.
  std::vector<std::pair<double, double>> extents;
  for (const auto& x : solutions) {
    if (x.ok) extents.emplace_back(std::abs(x.s[0]), x.s.tail<2>().norm());
  }
  std::sort(extents.begin(), extents.end());
  const double trust = parameterization_trust_distance(problem, options);
  double fast_limit = -1.0;
  constexpr int kLevels = 4;
  for (int level = 0; level < kLevels; ++level) {
    const std::size_t count = extents.size() * static_cast<std::size_t>(kLevels - level) / kLevels;
    if (count == 0) break;
    const double a = extents[count - 1].first;
    double b = 0.0;
    for (std::size_t q = 0; q < count; ++q) b = std::max(b, extents[q].second);
    const double bound = k.cylinder_error_bound(planar_of(problem).system(), a, b);
    if (level == 0 || bound <= trust) summary.chart_error = bound;
    if (bound <= trust) {
      fast_limit = a;
      break;
    }
  }
  for (int r = 0; r < n; ++r) {
    const ChartSolver::Solution& x = solutions[static_cast<std::size_t>(r)];
    if (!x.ok || !(std::abs(x.s[0]) <= fast_limit)) continue;
    RaySolve& ray = rays[static_cast<std::size_t>(r)];
    ray.ok = true;
    ray.state = x.P;
    const State dz = x.P - planar_of(problem).saddle().state();
    ray.point = Eigen::Vector2d(dz[problem.energy_section().plane().u],
                                dz[problem.energy_section().plane().v]);
    ray.details.on_chart = true;
    ray.details.chart_point = x.s;
    ray.details.newton_iterations = x.iterations;
    ray.details.energy_residual = x.residual[1] * problem.energy();
    ray.details.angle_residual = x.residual[2];
    pending[static_cast<std::size_t>(r)] = 0;
    ++summary.chart_points;
  }
}

}  // namespace

double parameterization_trust_distance(const TransitProblem& problem,
                                       const ManifoldBoundaryOptions& options) {
  return options.parameterization_trust * options.tolerance *
         planar_of(problem).reference().semi_axes()[1];
}

FlowOptions ManifoldBoundaryOptions::DefaultFlow() {
  FlowOptions flow;
  flow.method = FlowMethod::kDop853;
  return flow;
}

bool ManifoldBoundaryOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (const std::string e = boundary_points_error(points, 3, "points"); !e.empty()) return fail(e);
  if (const std::string e = boundary_tolerance_error(tolerance, "tolerance"); !e.empty()) {
    return fail(e);
  }
  if (!(trace_tolerance > 0.0)) {
    return fail("trace_tolerance must be > 0, got " + format_number(trace_tolerance));
  }
  if (!(forward_time >= 0.0)) return fail("forward_time must be >= 0 (0: automatic)");
  if (!(time_limit >= 0.0)) return fail("time_limit must be >= 0 (0: automatic)");
  if (max_newton_iterations < 1) return fail("max_newton_iterations must be >= 1");
  if (threads < 0)
    return fail("threads must be >= 0 (0: all hardware threads), got " + format_number(threads));
  if (start_order != 1 && start_order != 2) {
    return fail("start_order must be 1 or 2, got " + format_number(start_order));
  }
  if (parameterization_order < 1 || parameterization_order > 60) {
    return fail("parameterization_order must be 1..60, got " +
                format_number(parameterization_order));
  }
  if (!(parameterization_trust > 0.0) || !std::isfinite(parameterization_trust)) {
    return fail("parameterization_trust must be > 0, got " + format_number(parameterization_trust));
  }
  if (trace_points < 8)
    return fail("trace_points must be >= 8, got " + format_number(trace_points));
  if (max_trace_steps < 1) return fail("max_trace_steps must be >= 1");
  if (start_guess && (!start_guess->allFinite() || !((*start_guess)[1] > 0.0))) {
    return fail("start_guess (b, s) must be finite with s > 0, got (" +
                format_number((*start_guess)[0]) + ", " + format_number((*start_guess)[1]) + ")");
  }
  if (!(refine_rates > 0.0) || !std::isfinite(refine_rates)) {
    return fail("refine_rates must be > 0 (forward time in units of 1 / beta1), got " +
                format_number(refine_rates));
  }
  return flow.IsValid(error);
}

std::string ManifoldBoundarySummary::BriefReport() const {
  std::ostringstream out;
  out << "stable manifold: " << points_ok << "/" << points << " points, " << integrations
      << " variational shots (" << newton_iterations << " Newton iterations, " << linear_final_steps
      << " ended by a linear step; rays on " << threads << " thread(s)), tolerance " << tolerance;
  if (chart_points < points) {  // the flights' start and trace
    out << ", tau " << forward_time << ", flights from " << min_flight_time << " (start "
        << start_flight_time << "); start b " << start_azimuth << " s " << start_scale
        << " (linear b " << linear_azimuth << " s 1) after " << start_iterations << " shots at "
        << start_attempts << " azimuth(s); trace " << trace_steps << " steps (" << trace_rejected
        << " rejected): " << trace_message;
  }
  out << "; " << (closed ? "closed" : "NOT closed") << ", " << wall_seconds << " s";
  if (parameterization_order > 0) {
    out << "; parameterization of order " << parameterization_order << " ("
        << parameterization_seconds << " s): " << chart_points
        << " points solved on it without flights (" << chart_newton_iterations
        << " Newton iterations, error estimate " << chart_error << ")";
    if (start_on_parameterization) out << ", the others flown from it";
  } else if (!parameterization_message.empty()) {
    out << "; no parameterization: " << parameterization_message;
  }
  if (refined) {
    out << "; start points refined onto W^s (" << refinement_integrations
        << " forward flights, last correction <= " << max_refinement << ")";
  }
  return out.str();
}

std::string to_string(ManifoldTraceStop stop) {
  switch (stop) {
    case ManifoldTraceStop::kClosed:
      return "closed";
    case ManifoldTraceStop::kNoStart:
      return "no start point";
    case ManifoldTraceStop::kImageStands:
      return "image does not move";
    case ManifoldTraceStop::kMaxSteps:
      return "max trace steps";
    case ManifoldTraceStop::kStepTooSmall:
      return "step size below minimum";
  }
  return "unknown";
}

TransitBoundary stable_manifold_boundary(const TransitProblem& problem,
                                         const ManifoldBoundaryOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("stable_manifold_boundary: " + error);
  if (!problem.reaches_section()) {
    throw std::invalid_argument(
        "stable_manifold_boundary needs the linear trace to start from, "
        "but " +
        planar_of(problem).linear_trace(8).reason);
  }
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const double h = problem.energy();

  auto details = std::make_shared<ManifoldDetails>();
  ManifoldBoundarySummary& summary = details->summary;
  summary.points = options.points;
  summary.tolerance = options.tolerance;
  std::vector<RaySolve> rays(static_cast<std::size_t>(options.points));
  for (int k = 0; k < options.points; ++k)
    rays[static_cast<std::size_t>(k)].angle = 2.0 * kPi * k / options.points;
  std::vector<char> pending(static_cast<std::size_t>(options.points), 1);
  std::optional<StableManifoldParameterization> parameterization;
  if (options.start_surface == StartSurface::kParameterization) {
    ParameterizationOptions po;
    po.order = options.parameterization_order;
    po.sample_spheres = false;
    try {
      parameterization.emplace(problem.system(), problem.saddle(), h, po);
      summary.parameterization_order = po.order;
      summary.parameterization_seconds = parameterization->summary().seconds;
      solve_on_chart(problem, *parameterization, options, rays, pending, summary);
    } catch (const std::invalid_argument& e) {
      summary.parameterization_message = e.what();  // e.g. a model that cannot be recorded
      parameterization.reset();
    }
  }
  const int remaining = static_cast<int>(std::count(pending.begin(), pending.end(), 1));

  // The rays the parameterization did not solve: flights from the start surface.
  std::optional<std::pair<Eigen::Vector2d, Shot>> start_point;
  std::vector<TracePoint> trace;
  bool traced = true;
  struct RayCounts {
    long integrations = 0, refinements = 0;
  };
  std::vector<RayCounts> counts(static_cast<std::size_t>(options.points));
  summary.threads = 1;
  if (remaining > 0) {
    const Shooter shooter(problem, options, parameterization ? &*parameterization : nullptr);
    summary.start_on_parameterization = shooter.on_parameterization();
    std::string last_failure;  // of the start's shots: the model's own message, for instance
    start_point = find_start(shooter, h, options, summary, &last_failure);
    summary.forward_time = shooter.forward_time();
    summary.start_flight_time = start_point ? start_point->second.flight_time : 0.0;
    if (!start_point) {
      summary.trace_stop = ManifoldTraceStop::kNoStart;
      summary.trace_message = "no start point: the scalar Newton iteration in s failed at " +
                              format_number(summary.start_attempts) + " azimuths" +
                              (last_failure.empty() ? "" : " (last: " + last_failure + ")");
    }
    if (start_point) trace = trace_curve(shooter, h, *start_point, options, summary);
    traced = summary.trace_stop == ManifoldTraceStop::kClosed;
    summary.refined = shooter.refines(options.refine_start, summary.trace_min_flight_time);

    // The rays are independent once the trace exists: in parallel, each with its own counts.
    std::vector<int> todo;
    for (int k = 0; k < options.points; ++k) {
      if (pending[static_cast<std::size_t>(k)]) todo.push_back(k);
    }
    std::atomic<int> done{0};
    summary.threads = detail::parallel_for(
        static_cast<int>(todo.size()), traced ? options.threads : 1, [&](int q) {
          const int k = todo[static_cast<std::size_t>(q)];
          RaySolve& ray = rays[static_cast<std::size_t>(k)];
          if (!traced) {
            ray.failure = "no closed trace: " + summary.trace_message;
            return;
          }
          try {
            solve_ray(shooter, trace, options, h, ray,
                      &counts[static_cast<std::size_t>(k)].integrations,
                      summary.refined ? &counts[static_cast<std::size_t>(k)].refinements : nullptr);
          } catch (
              const std::exception& e) {  // e.g. a collision: a failed ray, not a failed boundary
            ray.ok = false;
            ray.failure = std::string("exception: ") + e.what();
          }
          if (options.progress) options.progress(++done, static_cast<int>(todo.size()));
        });
  } else {
    summary.trace_stop = ManifoldTraceStop::kClosed;
    summary.trace_message = "not needed: every ray solved on the parameterization";
  }

  TransitBoundary result;
  result.method = BoundaryMethod::kManifold;
  set_reference(&result, planar_of(problem).reference());
  int flown = 0;
  for (int k = 0; k < options.points; ++k) {
    const RaySolve& ray = rays[static_cast<std::size_t>(k)];
    summary.integrations += counts[static_cast<std::size_t>(k)].integrations;
    summary.refinement_integrations += counts[static_cast<std::size_t>(k)].refinements;
    summary.newton_iterations += ray.details.newton_iterations;
    if (ray.details.linear_final_step) ++summary.linear_final_steps;
    BoundaryPoint p;
    p.ok = ray.ok;
    p.failure = ray.failure;
    p.direction = Eigen::Vector2d(std::cos(ray.angle), std::sin(ray.angle));
    p.angle = ray.angle;
    p.integrations = counts[static_cast<std::size_t>(k)].integrations +
                     counts[static_cast<std::size_t>(k)].refinements;
    if (ray.ok) {
      p.point = ray.point;
      p.state = ray.state;
      place_on_ray(planar_of(problem).reference(), &p);
      p.angle = ray.angle;  // the ray's own angle, which the point meets to the tolerance
      p.direction = Eigen::Vector2d(std::cos(ray.angle), std::sin(ray.angle));
      if (!ray.details.on_chart) {
        summary.min_flight_time = flown == 0
                                      ? ray.details.flight_time
                                      : std::min(summary.min_flight_time, ray.details.flight_time);
        ++flown;
      }
      summary.max_refinement = std::max(summary.max_refinement, ray.details.refinement);
      ++summary.points_ok;
    } else {
      p.point = Eigen::Vector2d::Zero();
    }
    result.points.push_back(std::move(p));
    details->points.push_back(ray.details);
  }
  summary.closed = summary.points_ok == summary.points;
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.stop = summary.closed                  ? BoundaryStop::kComplete
                : remaining > 0 && !start_point ? BoundaryStop::kNoStart
                : remaining > 0 && !traced      ? BoundaryStop::kTraceIncomplete
                                                : BoundaryStop::kPartial;
  result.message = summary.BriefReport();
  BoundarySummary& common = result.summary;
  common.rays = options.points;
  common.rays_ok = summary.points_ok;
  common.rays_failed = options.points - summary.points_ok;
  common.integrations = summary.integrations + summary.refinement_integrations;
  common.newton_iterations = summary.newton_iterations;
  common.threads = summary.threads;
  common.tolerance = options.tolerance;
  common.wall_seconds = summary.wall_seconds;
  common.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  result.manifold = std::move(details);
  return result;
}

TransitBoundary stable_manifold_boundary(const TransitProblem& problem) {
  if (detail::planar_form(problem))
    return stable_manifold_boundary(problem, ManifoldBoundaryOptions{});
  return stable_manifold_boundary(problem, ManifoldShootingOptions{});
}

}  // namespace escape
