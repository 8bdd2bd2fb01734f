#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/root_finding.hpp"
#include "fixed_size_forms.hpp"
#include "parallel_for.hpp"
#include "planar_transit.hpp"
#include "quadratic_graph.hpp"
#include "stable_subspace_chart.hpp"

namespace escape {
namespace {

constexpr double kPi = std::numbers::pi;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The surface summary's tally of its points (any point type with ok, energy_residual and
// flight_time), one flight each.
template <class Point>
void tally_surface(const std::vector<Point>& points, double forward_time,
                   std::chrono::steady_clock::time_point start, EllipsoidSurfaceSummary* sum) {
  sum->points = static_cast<int>(points.size());
  sum->integrations = sum->points;
  sum->forward_time = forward_time;
  sum->min_flight_time = INFINITY;
  sum->max_flight_time = 0.0;
  for (const Point& p : points) {
    if (!p.ok) continue;
    ++sum->points_ok;
    sum->max_energy_residual = std::max(sum->max_energy_residual, std::abs(p.energy_residual));
    sum->min_flight_time = std::min(sum->min_flight_time, p.flight_time);
    sum->max_flight_time = std::max(sum->max_flight_time, p.flight_time);
  }
  if (sum->points_ok == 0) sum->min_flight_time = 0.0;
  sum->wall_seconds = seconds_since(start);
}

// The stop, message and common summary of a traced ellipsoid, the same for every N, from its
// points' tally in `details` (toward_count of them move towards the saddle); `empty` is the
// message when no meridian reached the section.
void finish_trace(TransitBoundary* t, std::shared_ptr<EllipsoidDetails> details, int count,
                  int toward_count, double chord_tolerance, const std::string& empty,
                  std::chrono::steady_clock::time_point start, std::clock_t cpu_start) {
  EllipsoidTraceSummary& sum = details->summary;
  sum.closed = sum.points_ok == count;
  sum.toward_saddle_fraction =
      sum.points_ok > 0 ? static_cast<double>(toward_count) / sum.points_ok : 0.0;
  if (sum.points_ok == 0) {
    t->stop = BoundaryStop::kEmpty;
    t->message = empty;
  } else if (!sum.closed) {
    t->stop = BoundaryStop::kPartial;
    t->message = "some meridians do not reach the section (first: " + t->first_failure() + ")";
  } else {
    t->stop = BoundaryStop::kComplete;
    t->message = sum.BriefReport();
  }
  sum.wall_seconds = seconds_since(start);
  BoundarySummary& common = t->summary;
  common.rays = count;
  common.rays_ok = sum.points_ok;
  common.rays_failed = count - sum.points_ok;
  common.integrations = sum.integrations;
  common.threads = sum.threads;
  common.tolerance = chord_tolerance;
  common.wall_seconds = sum.wall_seconds;
  common.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  t->ellipsoid = std::move(details);
}

// The periodic interpolant's kernel for n equispaced nodes: 1 at x = 0, 0 at the other
// nodes (Dirichlet kernel; for even n the Nyquist mode is split evenly).
double periodic_kernel(double x, int n) {
  x = std::remainder(x, 2.0 * kPi);
  const double s = std::sin(0.5 * x);
  if (std::abs(s) < 1e-14) return 1.0;
  if (n % 2 == 1) return std::sin(0.5 * n * x) / (n * s);
  return std::sin(0.5 * n * x) * std::cos(0.5 * x) / (n * s);
}

// One meridian's search for the section {z_i - z*_i = c}: where it starts (the linear
// latitude), its tolerances (absolute) and its budget of backward flights.
struct MeridianSearch {
  int coordinate = 0;
  double z_star = 0.0;
  double displacement = 0.0;
  double start_polar = 0.0;
  double section_tolerance = 0.0;
  double chord_tolerance = 0.0;
  double angle_tolerance = 0.0;
  int max_iterations = 0;
};

// The point where the meridian a -> shoot(a) (a in [0, pi], z_i largest at the pole a = 0) cuts
// the section, for any dimension of the state (Point: TwoDofEllipsoidPoint or EllipsoidPoint).
// Counts its flights in *iterations; throws std::runtime_error with the reason where it finds none.
template <class Point, class Shoot, class EnergyResidual>
Point solve_meridian(const MeridianSearch& search, Shoot&& shoot, EnergyResidual&& energy_residual,
                     int* iterations) {
  const int i = search.coordinate;
  const double z_star = search.z_star;
  const double c = search.displacement;
  const double a0 = search.start_polar;
  const double section_tolerance = search.section_tolerance;
  const double chord_tolerance = search.chord_tolerance;
  // F(a) = z_i(P(a)) - z*_i - c, decreasing in a (from the pole of max z_i).
  Point best;
  auto F = [&](double a, Point* out) {
    ++*iterations;
    *out = shoot(a);
    if (!out->ok) throw std::runtime_error(out->failure);
    return out->state[i] - z_star - c;
  };
  Point pa, pb;
  double a = a0, fa = F(a, &pa);
  if (std::abs(fa) <= section_tolerance) {
    best = pa;
  } else {
    // Bracket: step away from a0 towards the root, doubling, up to the pole.
    const double sign = fa > 0.0 ? 1.0 : -1.0;  // fa > 0: increase a
    double step = 0.02;
    double b = a, fb = fa;
    while (fb * fa > 0.0) {
      a = b;
      fa = fb;
      pa = pb.ok ? pb : pa;
      const double limit = sign > 0.0 ? kPi : 0.0;
      if (a == limit) {
        throw std::runtime_error(
            "the surface does not reach the section on this meridian (z_i - z*_i = " +
            format_number(fa + c) + " at the pole, section at " + format_number(c) + ")");
      }
      b = sign > 0.0 ? std::min(a + step, kPi) : std::max(a - step, 0.0);
      fb = F(b, &pb);
      step *= 2.0;
    }
    // Where a -> P swings fast (see the header), [a, b] can hold several crossings of
    // the section, far apart on the trace, and which one an interpolating root finder
    // lands on depends on its path. The trace point is the one bisection converges to:
    // [a, b] is halved until the chord between its two orbits is below the jump test's
    // scale (below), where it holds that crossing alone, and the root finder finishes.
    const double resolved_chord = 1e3 * chord_tolerance;
    while ((pa.state - pb.state).norm() > resolved_chord &&
           std::abs(b - a) > search.angle_tolerance &&
           std::min(std::abs(fa), std::abs(fb)) > section_tolerance) {
      if (*iterations >= search.max_iterations) {
        throw std::runtime_error("no convergence in " + format_number(search.max_iterations) +
                                 " flights (bisecting: bracket " + format_number(std::abs(b - a)) +
                                 " rad, chord " + format_number((pa.state - pb.state).norm()) +
                                 ")");
      }
      const double m = 0.5 * (a + b);
      Point pm;
      const double fm = F(m, &pm);
      if ((fm > 0.0) == (fa > 0.0)) {
        a = m;
        fa = fm;
        pa = pm;
      } else {
        b = m;
        fb = fm;
        pb = pm;
      }
    }
    // The latitude by the bracketing root finder on [a, b]; every flight is kept, for
    // the chord between the orbits at the ends of the bracket.
    std::vector<std::pair<double, Point>> flights = {{a, pa}, {b, pb}};
    auto flight_at = [&](double x) -> const Point& {
      return std::find_if(flights.begin(), flights.end(),
                          [&](const auto& flight) { return flight.first == x; })
          ->second;
    };
    RootOptions latitude;
    latitude.absolute_tolerance = search.angle_tolerance;
    latitude.relative_tolerance = 0.0;
    latitude.function_tolerance = section_tolerance;
    latitude.max_iterations = std::max(1, search.max_iterations - *iterations);
    latitude.bracket_converged = [&](const RootBracket& r) {
      return (flight_at(r.lower).state - flight_at(r.upper).state).norm() <= chord_tolerance;
    };
    const RootSummary root = find_root(
        [&](double x) {
          Point p;
          const double residual = F(x, &p);
          flights.emplace_back(x, p);
          return residual;
        },
        a, b, fa, fb, latitude);
    a = root.bracket.lower;
    b = root.bracket.upper;
    fa = root.bracket.f_lower;
    fb = root.bracket.f_upper;
    pa = flight_at(a);
    pb = flight_at(b);
    if (!root.converged()) {
      throw std::runtime_error("no convergence in " + format_number(search.max_iterations) +
                               " flights (" + to_string(root.stop) + ", bracket " +
                               format_number(std::abs(b - a)) + " rad, chord " +
                               format_number((pa.state - pb.state).norm()) + ")");
    }
    // The chord between the two orbits of the bracket, cut by the section: the
    // parametrization a -> P is noisy along W^s (start errors in the fast stable
    // direction grow like exp(beta2 tau) in the backward flight, see the header) but
    // both ends lie on W^s ∩ {E = h}, so the chord's point is on it up to the chord's
    // sagitta.
    if (std::abs(fa) <= section_tolerance || std::abs(fb) <= section_tolerance) {
      best = std::abs(fa) < std::abs(fb) ? pa : pb;
    } else if ((pa.state - pb.state).norm() > resolved_chord) {
      // The bracket closed in a but not on the surface: the map a -> P jumps here (a
      // chord slightly above the tolerance is the parametrization's jitter).
      throw std::runtime_error(
          "the parametrization jumps across the section on this "
          "meridian (chord " +
          format_number((pa.state - pb.state).norm()) + ")");
    } else {
      const double w = fa / (fa - fb);
      best = pa;
      best.polar = a + w * (b - a);
      best.state = pa.state + w * (pb.state - pa.state);
      best.flight_time = pa.flight_time + w * (pb.flight_time - pa.flight_time);
      best.energy_residual = energy_residual(best.state);
    }
  }
  return best;
}

}  // namespace

double radial_deviation(const std::vector<Eigen::Vector2d>& points,
                        const std::vector<double>& ray_radii, const Ellipse2& reference) {
  const int n = static_cast<int>(ray_radii.size());
  if (n < 3) {
    throw std::invalid_argument("radial_deviation: need at least 3 ray radii, got " +
                                format_number(n));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
  double worst = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector2d w = eig.operatorSqrt() * (p - reference.center);
    const double theta = std::atan2(w[1], w[0]);
    double r = 0.0;
    for (int k = 0; k < n; ++k) {
      r += ray_radii[static_cast<std::size_t>(k)] * periodic_kernel(theta - 2.0 * kPi * k / n, n);
    }
    worst = std::max(worst, std::abs(w.norm() - r));
  }
  return worst;
}

bool TwoDofNonlinearEllipsoidOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(forward_time >= 0.0) || !std::isfinite(forward_time))
    return fail("forward_time must be >= 0 (0: automatic), got " + format_number(forward_time));
  if (!(time_limit >= 0.0) || !std::isfinite(time_limit))
    return fail("time_limit must be >= 0 (0: automatic), got " + format_number(time_limit));
  if (pole_coordinate < 0 || pole_coordinate >= kStateDimension)
    return fail("pole_coordinate must be 0..3, got " + format_number(pole_coordinate));
  if (!(angle_tolerance > 0.0)) return fail("angle_tolerance must be > 0");
  if (!(section_tolerance > 0.0)) return fail("section_tolerance must be > 0");
  if (!(chord_tolerance > 0.0)) return fail("chord_tolerance must be > 0");
  if (max_trace_iterations < 2) return fail("max_trace_iterations must be >= 2");
  if (!(reach_tolerance > 0.0)) return fail("reach_tolerance must be > 0");
  if (max_reach_iterations < 1) return fail("max_reach_iterations must be >= 1");
  if (threads < 0) return fail("threads must be >= 0, got " + format_number(threads));
  return flow.IsValid(error);
}

std::string EllipsoidSurfaceSummary::BriefReport() const {
  std::ostringstream out;
  out << "nonlinear ellipsoid surface: " << points_ok << "/" << points << " points, "
      << integrations << " backward flights (tau " << forward_time << ", flight times "
      << min_flight_time << " to " << max_flight_time << "), max |E - h| " << max_energy_residual
      << ", " << threads << " threads, " << wall_seconds << " s";
  return out.str();
}

std::string EllipsoidTraceSummary::BriefReport() const {
  std::ostringstream out;
  out << "nonlinear ellipsoid trace: " << points_ok << "/" << points << " meridians, "
      << integrations << " backward flights ("
      << (points > 0 ? static_cast<double>(integrations) / points : 0.0)
      << " per point), max |section residual| " << max_section_residual << ", max |E - h| "
      << max_energy_residual << ", towards the saddle " << toward_saddle_fraction << ", "
      << (closed ? "closed" : "NOT closed") << ", " << threads << " threads, " << wall_seconds
      << " s";
  return out.str();
}

namespace {

// The 2-DOF ellipsoid's flights run on the fixed-size flow, and its chart on 4-vectors.
const char* const kEllipsoid = "TwoDofNonlinearTransitionEllipsoid";
const char* const kFlights = "its flights run on the fixed-size system";
const char* const kAnySystem = " (NonlinearTransitionEllipsoid takes any system)";

// The chart of E^s at energy h with the options' forward time (default 14 / beta1), the
// options checked first.
StableSubspaceChart ellipsoid_chart(const TwoDofSaddle& saddle, double energy,
                                    const TwoDofNonlinearEllipsoidOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) {
    throw std::invalid_argument("NonlinearTransitionEllipsoid: " + error);
  }
  const double beta1 = saddle.normal_form.damped.beta1;
  try {
    return StableSubspaceChart(saddle, energy,
                               options.forward_time > 0.0 ? options.forward_time : 14.0 / beta1);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("NonlinearTransitionEllipsoid: ") + e.what());
  }
}

}  // namespace

TwoDofNonlinearTransitionEllipsoid::TwoDofNonlinearTransitionEllipsoid(
    const DynamicalSystem& system, const Saddle& saddle, double energy,
    const TwoDofNonlinearEllipsoidOptions& options)
    : system_(detail::fixed_size_system(system, kEllipsoid, kFlights, kAnySystem)),
      saddle_(detail::fixed_size_saddle(saddle, kEllipsoid, kFlights, kAnySystem)),
      energy_(energy),
      options_(options),
      chart_(
          std::make_shared<const StableSubspaceChart>(ellipsoid_chart(saddle_, energy, options))) {
  saddle_energy_ = system_.hamiltonian(saddle_.state());
  tau_ = chart_->forward_time();
  time_limit_ = options.time_limit > 0.0 ? options.time_limit
                                         : 4.0 * tau_ + 20.0 / saddle_.normal_form.damped.beta2;
  frame_ = std::make_shared<const Frame>(frame(options.pole_coordinate));
}

TwoDofNonlinearTransitionEllipsoid::Frame TwoDofNonlinearTransitionEllipsoid::frame(
    int coordinate) const {
  return chart_->frame(coordinate);
}

double TwoDofNonlinearTransitionEllipsoid::energy_of(const State& z) const {
  if (options_.mode == EnergyMode::kQuadratic) {
    return saddle_.linearization.quadratic_energy(z - saddle_.state());
  }
  return system_.hamiltonian(z) - saddle_energy_;
}

Eigen::Vector3d TwoDofNonlinearTransitionEllipsoid::sphere_direction(const State& z) const {
  const Eigen::Vector3d y = chart_->sphere_coordinates(z - saddle_.state());
  // Frame coordinates: (e1, e2, pole) components, so that the pole is the third axis.
  return Eigen::Vector3d(y.dot(frame_->e1), y.dot(frame_->e2), y.dot(frame_->pole)).normalized();
}

TwoDofEllipsoidPoint TwoDofNonlinearTransitionEllipsoid::shoot_direction(
    const Eigen::Vector3d& y) const {
  TwoDofEllipsoidPoint p;
  const State& eq = saddle_.state();
  p.linear = eq + chart_->to_linear() * y;
  p.start = eq + chart_->to_start() * y;
  const double h = energy_;
  const std::vector<TwoDofFlowEvent> events = {
      {"E = h", [this, h](double, const State& z) { return energy_of(z) - h; },
       EventDirection::kAny, true}};
  const TwoDofFlowResult r = integrate(system_, p.start, 0.0, -time_limit_, events, options_.flow);
  if (r.stop != FlowStop::kTerminalEvent || r.events.empty()) {
    p.failure = "the backward orbit did not reach E = h within " + format_number(time_limit_) +
                " (" + to_string(r.stop) + (r.message.empty() ? "" : ": " + r.message) + ")";
    return p;
  }
  p.state = r.events.back().z;
  p.flight_time = -r.events.back().t;
  p.energy_residual = energy_of(p.state) - h;
  p.ok = true;
  return p;
}

TwoDofEllipsoidPoint TwoDofNonlinearTransitionEllipsoid::shoot(const Frame& f, double polar,
                                                               double azimuth) const {
  const Eigen::Vector3d y = std::cos(polar) * f.pole +
                            std::sin(polar) * (std::cos(azimuth) * f.e1 + std::sin(azimuth) * f.e2);
  TwoDofEllipsoidPoint p = shoot_direction(y);
  p.polar = polar;
  p.azimuth = azimuth;
  return p;
}

TwoDofEllipsoidPoint TwoDofNonlinearTransitionEllipsoid::point(double polar, double azimuth) const {
  return shoot(*frame_, polar, azimuth);
}

TwoDofEllipsoidSurface TwoDofNonlinearTransitionEllipsoid::surface(int rows, int columns) const {
  if (rows < 3 || columns < 3) {
    throw std::invalid_argument(
        "NonlinearTransitionEllipsoid::surface: need rows >= 3 and "
        "columns >= 3, got " +
        format_number(rows) + " x " + format_number(columns));
  }
  const auto start = std::chrono::steady_clock::now();
  TwoDofEllipsoidSurface s;
  s.rows = rows;
  s.columns = columns;
  s.points.resize(static_cast<std::size_t>(rows * columns));
  s.summary.threads = detail::parallel_for(rows * columns, options_.threads, [&](int k) {
    const int i = k / columns, j = k % columns;
    s.points[static_cast<std::size_t>(k)] =
        shoot(*frame_, kPi * i / (rows - 1), 2.0 * kPi * j / columns);
  });
  tally_surface(s.points, tau_, start, &s.summary);
  return s;
}

TransitBoundary TwoDofNonlinearTransitionEllipsoid::trace(const SectionPlane& plane,
                                                          int points) const {
  if (points < 3) {
    throw std::invalid_argument(
        "NonlinearTransitionEllipsoid::trace: need at least 3 points, "
        "got " +
        format_number(points));
  }
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const Frame f = frame(plane.coordinate);
  const int i = plane.coordinate;
  const double c = plane.displacement;
  const double z_star = saddle_.state()[i];
  const double section_tolerance = options_.section_tolerance * f.pole_extent;
  // The linear trace is the latitude a0 (z_i = |g| cos a on L(h)); beyond the linear
  // ellipsoid's reach start from the nearer pole.
  const double a0 = std::acos(std::clamp(c / f.pole_extent, -1.0, 1.0));
  const double toward = plane.displacement > 0.0 ? -1.0 : 1.0;
  MeridianSearch search;
  search.coordinate = i;
  search.z_star = z_star;
  search.displacement = c;
  search.start_polar = a0;
  search.section_tolerance = section_tolerance;
  search.chord_tolerance = options_.chord_tolerance * f.pole_extent;
  search.angle_tolerance = options_.angle_tolerance;
  search.max_iterations = options_.max_trace_iterations;

  // One meridian as it is solved: its point and its details.
  struct Meridian {
    bool ok = false;
    std::string failure;
    Eigen::Vector2d point = Eigen::Vector2d::Zero();
    State state = State::Zero();
    EllipsoidMeridian details;
  };
  std::vector<Meridian> meridians(static_cast<std::size_t>(points));
  auto details = std::make_shared<EllipsoidDetails>();
  details->summary.threads = detail::parallel_for(points, options_.threads, [&](int k) {
    Meridian& meridian = meridians[static_cast<std::size_t>(k)];
    EllipsoidMeridian& tp = meridian.details;
    tp.azimuth = 2.0 * kPi * k / points;
    try {
      const TwoDofEllipsoidPoint best = solve_meridian<TwoDofEllipsoidPoint>(
          search, [&](double a) { return shoot(f, a, tp.azimuth); },
          [&](const State& z) { return energy_of(z) - energy_; }, &tp.iterations);
      meridian.ok = true;
      tp.polar = best.polar;
      meridian.state = best.state;
      tp.flight_time = best.flight_time;
      tp.energy_residual = best.energy_residual;
      const State dz = best.state - saddle_.state();
      tp.section_residual = dz[i] - c;
      meridian.point = Eigen::Vector2d(dz[plane.u], dz[plane.v]);
      tp.toward_saddle = toward * system_.vector_field(best.state)[i] > 0.0;
    } catch (const std::exception& e) {
      meridian.ok = false;
      meridian.failure = e.what();
      // Where the linear ellipsoid cuts the section on this meridian: its direction says
      // where the curve is missing.
      const Eigen::Vector3d y =
          std::cos(a0) * f.pole +
          std::sin(a0) * (std::cos(tp.azimuth) * f.e1 + std::sin(tp.azimuth) * f.e2);
      const State dz = chart_->to_linear() * y;
      meridian.point = Eigen::Vector2d(dz[plane.u], dz[plane.v]);
    }
  });

  TransitBoundary t;
  t.method = BoundaryMethod::kEllipsoid;
  // Placed on the rays of the unit circle about the saddle until a reference is given
  // (nonlinear_ellipsoid_boundary places them on the linear trace's).
  const Ellipse2 unit_circle;
  set_reference(&t, unit_circle);
  EllipsoidTraceSummary& sum = details->summary;
  sum.points = points;
  int toward_count = 0;
  for (const Meridian& m : meridians) {
    const EllipsoidMeridian& p = m.details;
    sum.integrations += p.iterations;
    BoundaryPoint point;
    point.ok = m.ok;
    point.failure = m.failure;
    point.point = m.point;
    point.state = m.state;
    point.integrations = p.iterations;
    if (m.ok) {
      place_on_ray(unit_circle, &point);
      ++sum.points_ok;
      toward_count += p.toward_saddle ? 1 : 0;
      sum.max_section_residual = std::max(sum.max_section_residual, std::abs(p.section_residual));
      sum.max_energy_residual = std::max(sum.max_energy_residual, std::abs(p.energy_residual));
    }
    t.points.push_back(std::move(point));
    details->meridians.push_back(p);
  }
  finish_trace(
      &t, std::move(details), points, toward_count, options_.chord_tolerance,
      "W^s ∩ {E = h} does not reach the section " + plane.spec + ": " + meridians.front().failure,
      start, cpu_start);
  return t;
}

TransitBoundary nonlinear_ellipsoid_boundary(const TransitProblem& problem, int points,
                                             TwoDofNonlinearEllipsoidOptions options) {
  const PlanarTransit& planar = detail::require_planar_form(
      problem, "the 2-DOF nonlinear ellipsoid (TwoDofNonlinearEllipsoidOptions)");
  options.mode = problem.energy_mode();
  const TwoDofNonlinearTransitionEllipsoid ellipsoid(problem.system(), problem.saddle(),
                                                     problem.energy(), options);
  TransitBoundary boundary = ellipsoid.trace(planar.section(), points);
  if (problem.reaches_section()) {
    place_on_rays(&boundary, planar.reference());
    // A failed meridian's direction and angle are those of its linear estimate (trace()
    // leaves it in `point`); it has no point of its own.
    for (BoundaryPoint& p : boundary.points) {
      if (p.ok) continue;
      BoundaryPoint estimate = p;
      place_on_ray(planar.reference(), &estimate);
      p.angle = estimate.angle;
      p.direction = estimate.direction;
      p.point = Eigen::VectorXd();
    }
  }
  return boundary;
}

EllipsoidReach TwoDofNonlinearTransitionEllipsoid::reach(int coordinate, int direction) const {
  if (direction != -1 && direction != 1) {
    throw std::invalid_argument(
        "NonlinearTransitionEllipsoid::reach: direction must be -1 "
        "(minimum) or +1 (maximum), got " +
        format_number(direction));
  }
  const Frame f = frame(coordinate);
  EllipsoidReach r;
  r.coordinate = coordinate;
  r.direction = direction;
  r.linear_value = direction * f.pole_extent;
  const double z_star = saddle_.state()[coordinate];
  // Maximize s(y) = direction * (z_i(P(y)) - z*_i) on a chart around y0:
  // y(u, v) = normalize(y0 + u e1 + v e2).
  Eigen::Vector3d y0 = direction * f.pole;
  auto value = [&](const Eigen::Vector3d& y, TwoDofEllipsoidPoint* out) {
    ++r.integrations;
    *out = shoot_direction(y.normalized());
    if (!out->ok) throw std::runtime_error(out->failure);
    return direction * (out->state[coordinate] - z_star);
  };
  try {
    double step = 1e-3;  // finite-difference step on the chart [rad]
    double previous = INFINITY;
    TwoDofEllipsoidPoint centre;
    for (r.iterations = 1; r.iterations <= options_.max_reach_iterations; ++r.iterations) {
      const Eigen::Vector3d e1 = y0.unitOrthogonal();
      const Eigen::Vector3d e2 = y0.cross(e1);
      auto at = [&](double u, double v) {
        TwoDofEllipsoidPoint p;
        return value(y0 + u * e1 + v * e2, &p);
      };
      const double f0 = value(y0, &centre);
      const double fpu = at(step, 0), fmu = at(-step, 0), fpv = at(0, step), fmv = at(0, -step);
      const double fpp = at(step, step), fmm = at(-step, -step), fpm = at(step, -step),
                   fmp = at(-step, step);
      const Eigen::Vector2d grad((fpu - fmu) / (2 * step), (fpv - fmv) / (2 * step));
      Eigen::Matrix2d hess;
      hess(0, 0) = (fpu - 2 * f0 + fmu) / (step * step);
      hess(1, 1) = (fpv - 2 * f0 + fmv) / (step * step);
      hess(0, 1) = hess(1, 0) = (fpp - fpm - fmp + fmm) / (4 * step * step);
      // A maximum: -hess positive definite; otherwise a bounded gradient step.
      Eigen::Vector2d delta;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> he(hess);
      if (he.eigenvalues().maxCoeff() < 0.0) {
        delta = -hess.ldlt().solve(grad);
      } else {
        delta = 0.1 * grad.normalized();
      }
      if (delta.norm() > 0.3) delta *= 0.3 / delta.norm();
      r.last_step = delta.norm();
      r.value = direction * f0;
      r.state = centre.state;
      y0 = (y0 + delta[0] * e1 + delta[1] * e2).normalized();
      // Converged when the step is small, or when the steps stall at the jitter of the
      // parametrization (see the header) with the extreme value settled: near the extreme
      // the value is stationary, so a small step error barely changes it.
      const bool settled = r.iterations > 3 && r.last_step < 1e-3 &&
                           std::abs(r.value - previous) <= 1e-8 * f.pole_extent;
      previous = r.value;
      if (r.last_step <= options_.reach_tolerance || settled) {
        r.converged = true;
        break;
      }
      step = std::clamp(10.0 * r.last_step, 1e-4, 1e-3);
    }
    if (!r.converged) {
      r.failure = "no convergence in " + format_number(options_.max_reach_iterations) +
                  " Newton steps (last step " + format_number(r.last_step) + " rad)";
    } else {
      // The value at the final point (the step just taken is below the tolerance).
      TwoDofEllipsoidPoint p;
      r.value = direction * value(y0, &p);
      r.state = p.state;
    }
  } catch (const std::exception& e) {
    r.converged = false;
    r.failure = e.what();
  }
  return r;
}

// --- N degrees of freedom.

namespace {

// The refinement's forward flights grow by this many unstable e-foldings per stage (an error
// along u1 grows by exp(beta1 t) forward: short stages keep each Newton step linear).
constexpr double kRefineStageRates = 3.0;

// Columns: an orthonormal basis of the complement of the vector v (the last columns of the
// Householder reflection that maps v to its first axis).
Eigen::MatrixXd orthogonal_complement(const Eigen::VectorXd& v) {
  const Eigen::Index n = v.size();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr{Eigen::MatrixXd(v)};
  return (qr.householderQ() * Eigen::MatrixXd::Identity(n, n)).rightCols(n - 1);
}

void check_ellipsoid_problem(const TransitProblem& problem,
                             const NonlinearEllipsoidOptions& options) {
  const std::string who = "nonlinear transition ellipsoid (N DOF): ";
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(who + error);
  const DampedSpectrum& damped = problem.saddle().normal_form.damped;
  if (!damped.saddle) {
    throw std::invalid_argument(who + "the equilibrium is not an index-1 saddle (" +
                                damped.description + ")");
  }
  if (!damped.damped || problem.system().is_conservative()) {
    throw std::invalid_argument(
        who +
        "needs a damped saddle; without damping the stable set of energy h is the tube of the "
        "centre manifold's orbits, not a stable manifold of the saddle (use the bisection)");
  }
  if (!problem.reaches_section()) {
    throw std::invalid_argument(who + "needs the linear trace to start from, but " +
                                problem.linear_trace().reason);
  }
}

}  // namespace

bool NonlinearEllipsoidOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(forward_time >= 0.0) || !std::isfinite(forward_time))
    return fail("forward_time must be >= 0 (0: 5 / beta1), got " + format_number(forward_time));
  if (!(time_limit >= 0.0) || !std::isfinite(time_limit))
    return fail("time_limit must be >= 0 (0: automatic), got " + format_number(time_limit));
  if (!(angle_tolerance > 0.0))
    return fail("angle_tolerance must be > 0, got " + format_number(angle_tolerance));
  if (!(section_tolerance > 0.0))
    return fail("section_tolerance must be > 0, got " + format_number(section_tolerance));
  if (!(chord_tolerance > 0.0))
    return fail("chord_tolerance must be > 0, got " + format_number(chord_tolerance));
  if (max_trace_iterations < 2)
    return fail("max_trace_iterations must be >= 2, got " + format_number(max_trace_iterations));
  if (!(refine_rates >= 0.0) || !std::isfinite(refine_rates))
    return fail("refine_rates must be >= 0 (0: no refinement), got " + format_number(refine_rates));
  if (threads < 0)
    return fail("threads must be >= 0 (0: all hardware threads), got " + format_number(threads));
  if (flow.method == FlowMethod::kBdf) {
    return fail("flow.method = bdf: the variational equations need another method");
  }
  return flow.IsValid(error);
}

NonlinearTransitionEllipsoid::NonlinearTransitionEllipsoid(const TransitProblem& problem,
                                                           const NonlinearEllipsoidOptions& options)
    : problem_(problem), options_(options) {
  check_ellipsoid_problem(problem, options);
  const Saddle& saddle = problem.saddle();
  const DampedSpectrum& damped = saddle.normal_form.damped;
  tau_ = options.forward_time > 0.0 ? options.forward_time : 5.0 / damped.beta1;
  time_limit_ = options.time_limit > 0.0 ? options.time_limit : 4.0 * tau_ + 20.0 / damped.beta2;

  // E^s = {n . dz = 0} (n is orthogonal to every stable right eigenvector) and H2 on it.
  const Eigen::MatrixXd basis = orthogonal_complement(damped.unstable_left.normalized());
  const Eigen::MatrixXd q = 0.5 * basis.transpose() * saddle.linearization.hessian * basis;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(q);
  const std::string who = "nonlinear transition ellipsoid (N DOF): ";
  // As in 2 DOF: vanishing damping stretches the ellipsoid into the tube.
  const double roundoff =
      1e3 * std::numeric_limits<double>::epsilon() * eig.eigenvalues().cwiseAbs().maxCoeff();
  if (std::abs(eig.eigenvalues()[0]) <= roundoff) {
    throw std::invalid_argument(
        who + "the damping is too weak for this method (" + damped.description +
        "): H2 on the stable subspace vanishes to round-off (smallest eigenvalue " +
        format_number(eig.eigenvalues()[0]) + "); the bisection method needs no damping");
  }
  if (!(eig.eigenvalues()[0] > 0.0)) {
    throw std::invalid_argument(
        who + "H2 is not positive on the stable subspace (smallest eigenvalue " +
        format_number(eig.eigenvalues()[0]) + "), so {H2 = h} is no ellipsoid there");
  }
  to_linear_ = basis * (std::sqrt(problem.energy()) * eig.operatorInverseSqrt());
  to_start_ = (saddle.linearization.A * tau_).exp() * to_linear_;
  // The start points lifted onto the quadratic graph of W^s: their error off W^s is then of
  // third order in their size.
  basis_ = basis;
  unstable_ = damped.unstable;
  graph_ = detail::quadratic_graph<Eigen::Dynamic>(
      problem.system(), saddle.state(), basis, damped.unstable_left,
      Eigen::MatrixXd(basis.transpose() * saddle.linearization.A * basis), damped.beta1);

  // The pole: where L(h) reaches furthest along z_f; the linear trace is the latitude a0.
  const Eigen::VectorXd g = to_linear_.row(problem.fixed()).transpose();
  pole_extent_ = g.norm();
  pole_ = g / pole_extent_;
  latitude_basis_ = orthogonal_complement(pole_);
  start_polar_ = std::acos(std::clamp(problem.displacement() / pole_extent_, -1.0, 1.0));
  const std::vector<int>& free = problem.linear_trace().free;
  Eigen::MatrixXd free_rows(static_cast<Eigen::Index>(free.size()), to_linear_.cols());
  for (std::size_t k = 0; k < free.size(); ++k) {
    free_rows.row(static_cast<Eigen::Index>(k)) = to_linear_.row(free[k]);
  }
  latitude_center_ = std::cos(start_polar_) * free_rows * pole_;
  const Eigen::MatrixXd latitude_map = std::sin(start_polar_) * free_rows * latitude_basis_;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(latitude_map);
  if (!lu.isInvertible()) {
    throw std::invalid_argument(who +
                                "the latitude of the section does not map onto the linear trace "
                                "(the section touches the linear ellipsoid at its pole)");
  }
  trace_to_latitude_ = lu.inverse();
}

EllipsoidPoint NonlinearTransitionEllipsoid::point(const Eigen::VectorXd& sphere) const {
  if (sphere.size() != sphere_size() || !sphere.allFinite() || !(sphere.norm() > 0.0)) {
    throw std::invalid_argument("NonlinearTransitionEllipsoid::point: need a nonzero vector of " +
                                format_number(sphere_size()) + " finite entries");
  }
  EllipsoidPoint p;
  p.sphere = sphere.normalized();
  const Eigen::VectorXd& eq = problem_.saddle().state();
  p.linear = eq + to_linear_ * p.sphere;
  const Eigen::VectorXd linear_start = to_start_ * p.sphere;
  const Eigen::VectorXd c = basis_.transpose() * linear_start;
  p.start = eq + linear_start + 0.5 * c.dot(graph_ * c) * unstable_;
  if (!refine_onto_manifold(&p)) return p;
  const EnergySection& section = problem_.energy_section();
  const double h = problem_.energy();
  const std::vector<FlowEvent> events = {
      {"E = h",
       [&section, h](double, const Eigen::VectorXd& z) { return section.energy_of(z) - h; },
       EventDirection::kAny, true}};
  const FlowResult r =
      integrate(problem_.system(), p.start, 0.0, -time_limit_, events, options_.flow);
  if (r.stop != FlowStop::kTerminalEvent || r.events.empty()) {
    p.failure = "the backward orbit did not reach E = h within " + format_number(time_limit_) +
                " (" + to_string(r.stop) + (r.message.empty() ? "" : ": " + r.message) + ")";
    return p;
  }
  p.state = r.events.back().z;
  p.flight_time = -r.events.back().t;
  p.energy_residual = section.energy_of(p.state) - h;
  p.ok = true;
  return p;
}

bool NonlinearTransitionEllipsoid::refine_onto_manifold(EllipsoidPoint* p) const {
  const Eigen::VectorXd& eq = problem_.saddle().state();
  const DampedSpectrum& damped = problem_.saddle().normal_form.damped;
  const Eigen::VectorXd& left = damped.unstable_left;
  const int stages = static_cast<int>(std::ceil(options_.refine_rates / kRefineStageRates));
  for (int stage = 1; stage <= stages; ++stage) {
    const double t = stage * kRefineStageRates / damped.beta1;
    const VariationalResult r =
        integrate_variational(problem_.system(), p->start, unstable_, 0.0, t, {}, options_.flow);
    if (r.flow.stop != FlowStop::kReachedEnd) {
      p->failure = "the forward refinement flight failed: " + r.flow.message;
      return false;
    }
    // R = n . dz - c^T G c / 2 at the end, c = B^T (dz - (n . dz) u1), and dR/du along u1.
    const Eigen::VectorXd dz = r.flow.z_final - eq;
    const Eigen::VectorXd c = basis_.transpose() * (dz - left.dot(dz) * unstable_);
    const Eigen::VectorXd gc = graph_ * c;
    const double residual = left.dot(dz) - 0.5 * c.dot(gc);
    const Eigen::VectorXd v = r.tangents_final.col(0);
    const double slope = left.dot(v) - gc.dot(basis_.transpose() * (v - left.dot(v) * unstable_));
    if (!(std::abs(slope) > 0.0) || !std::isfinite(residual)) {
      p->failure = "the forward refinement has no slope along the unstable eigenvector";
      return false;
    }
    p->start -= (residual / slope) * unstable_;
    ++p->refinement_flights;
  }
  return true;
}

EllipsoidSurface NonlinearTransitionEllipsoid::surface(int count) const {
  if (count < 1) {
    throw std::invalid_argument("NonlinearTransitionEllipsoid::surface: need count >= 1, got " +
                                format_number(count));
  }
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Eigen::VectorXd> sphere = sphere_directions(sphere_size(), count);
  EllipsoidSurface s;
  s.points.resize(static_cast<std::size_t>(count));
  EllipsoidSurfaceSummary& sum = s.summary;
  sum.threads = detail::parallel_for(count, options_.threads, [&](int k) {
    s.points[static_cast<std::size_t>(k)] = point(sphere[static_cast<std::size_t>(k)]);
  });
  tally_surface(s.points, tau_, start, &sum);
  return s;
}

Eigen::VectorXd NonlinearTransitionEllipsoid::meridian(const Eigen::VectorXd& direction) const {
  const HyperEllipsoid& e = problem_.linear_trace().ellipsoid;
  if (direction.size() != e.dimension() || !direction.allFinite() ||
      std::abs(direction.norm() - 1.0) > 1e-12) {
    throw std::invalid_argument(
        "NonlinearTransitionEllipsoid: a direction must be a unit vector of " +
        format_number(e.dimension()) + " finite entries, got one of " +
        format_number(static_cast<long>(direction.size())) + " entries and norm " +
        format_number(direction.norm()));
  }
  const Eigen::VectorXd x = e.point(direction);
  return latitude_basis_ * (trace_to_latitude_ * (x - latitude_center_)).normalized();
}

TransitBoundary NonlinearTransitionEllipsoid::trace(
    const std::vector<Eigen::VectorXd>& directions) const {
  if (directions.empty()) {
    throw std::invalid_argument("NonlinearTransitionEllipsoid::trace: need at least 1 direction");
  }
  std::vector<Eigen::VectorXd> meridians;
  for (const Eigen::VectorXd& u : directions) meridians.push_back(meridian(u));
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const int count = static_cast<int>(directions.size());
  const int i = problem_.fixed();
  const double c = problem_.displacement();
  const Eigen::VectorXd& eq = problem_.saddle().state();
  const SectionTrace& linear = problem_.linear_trace();
  const HyperEllipsoid& reference = linear.ellipsoid;
  const Eigen::MatrixXd normalize =
      reference.semi_axes.cwiseInverse().asDiagonal() * reference.axes.transpose();
  MeridianSearch search;
  search.coordinate = i;
  search.z_star = eq[i];
  search.displacement = c;
  search.start_polar = start_polar_;
  search.section_tolerance = options_.section_tolerance * pole_extent_;
  // The chord between the bracketing orbits is cut by the section; where a -> P(a) bends
  // sharply its sagitta is as large as the chord, so the chord is resolved on the scale of
  // the trace (whose smallest semi-axis sets the radius's error), not of the ellipsoid.
  search.chord_tolerance = options_.chord_tolerance * reference.semi_axes.minCoeff();
  search.angle_tolerance = options_.angle_tolerance;
  search.max_iterations = options_.max_trace_iterations;
  const double toward = c > 0.0 ? -1.0 : 1.0;

  TransitBoundary t;
  t.method = BoundaryMethod::kEllipsoid;
  t.reference = reference;
  t.frame = DirectionFrame::kPrincipal;
  t.points.resize(directions.size());
  auto details = std::make_shared<EllipsoidDetails>();
  details->meridians.resize(directions.size());
  std::atomic<int> done{0};
  details->summary.threads = detail::parallel_for(count, options_.threads, [&](int k) {
    const auto index = static_cast<std::size_t>(k);
    BoundaryPoint& found = t.points[index];
    EllipsoidMeridian& tp = details->meridians[index];
    tp.direction = directions[index];
    tp.meridian = meridians[index];
    int iterations = 0;
    long refinements = 0;
    try {
      const EllipsoidPoint best = solve_meridian<EllipsoidPoint>(
          search,
          [&](double a) {
            EllipsoidPoint p = point(std::cos(a) * pole_ + std::sin(a) * tp.meridian);
            p.polar = a;
            refinements += p.refinement_flights;
            return p;
          },
          [&](const Eigen::VectorXd& z) {
            return problem_.energy_section().energy_of(z) - problem_.energy();
          },
          &iterations);
      tp.polar = best.polar;
      tp.flight_time = best.flight_time;
      tp.energy_residual = best.energy_residual;
      const Eigen::VectorXd dz = best.state - eq;
      tp.section_residual = dz[i] - c;
      tp.toward_saddle = toward * problem_.system().vector_field(best.state)[i] > 0.0;
      Eigen::VectorXd x(static_cast<Eigen::Index>(linear.free.size()));
      for (std::size_t m = 0; m < linear.free.size(); ++m) {
        x[static_cast<Eigen::Index>(m)] = dz[linear.free[m]];
      }
      const Eigen::VectorXd w = normalize * (x - reference.center);
      found.ok = true;
      found.point = x;
      found.state = best.state;
      found.radius = w.norm();
      found.direction = w / found.radius;
      if (w.size() == 2) {
        found.angle = std::atan2(w[1], w[0]);
        if (found.angle < 0.0) found.angle += 2.0 * kPi;
      }
    } catch (const std::exception& e) {
      found.ok = false;
      found.failure = e.what();
      found.direction = directions[index];
    }
    tp.iterations = iterations;
    found.integrations = iterations + refinements;
    if (options_.progress) options_.progress(++done, count);
  });

  EllipsoidTraceSummary& sum = details->summary;
  sum.points = count;
  int toward_count = 0;
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const EllipsoidMeridian& p = details->meridians[k];
    sum.integrations += t.points[k].integrations;
    if (!t.points[k].ok) continue;
    ++sum.points_ok;
    toward_count += p.toward_saddle ? 1 : 0;
    sum.max_section_residual = std::max(sum.max_section_residual, std::abs(p.section_residual));
    sum.max_energy_residual = std::max(sum.max_energy_residual, std::abs(p.energy_residual));
  }
  finish_trace(&t, std::move(details), count, toward_count, options_.chord_tolerance,
               "W^s ∩ {E = h} does not reach the section on any meridian: " + t.first_failure(),
               start, cpu_start);
  return t;
}

TransitBoundary nonlinear_ellipsoid_boundary(const TransitProblem& problem, int rays,
                                             const NonlinearEllipsoidOptions& options) {
  if (rays < 1) {
    throw std::invalid_argument("nonlinear_ellipsoid_boundary: need rays >= 1, got " +
                                format_number(rays));
  }
  const NonlinearTransitionEllipsoid ellipsoid(problem, options);
  return ellipsoid.trace(sphere_directions(problem.linear_trace().ellipsoid.dimension(), rays));
}

TransitBoundary nonlinear_ellipsoid_boundary(const TransitProblem& problem, int points) {
  if (detail::planar_form(problem))
    return nonlinear_ellipsoid_boundary(problem, points, TwoDofNonlinearEllipsoidOptions{});
  return nonlinear_ellipsoid_boundary(problem, points, NonlinearEllipsoidOptions{});
}

}  // namespace escape
