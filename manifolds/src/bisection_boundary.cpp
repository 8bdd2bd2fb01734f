#include "escape/manifolds/bisection_boundary.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "escape/core/format.hpp"
#include "escape/manifolds/boundary_limits.hpp"
#include "escape/manifolds/format_vector.hpp"
#include "parallel_for.hpp"
#include "planar_transit.hpp"
#include "ray_bracket.hpp"

namespace escape {
namespace {

using Eigen::VectorXd;

// A state before it is known: the 2-DOF state's zero, an empty N-DOF one.
template <class Z>
Z no_state() {
  if constexpr (Z::SizeAtCompileTime == Eigen::Dynamic) {
    return Z();
  } else {
    return Z::Zero();
  }
}

// One classified point of a ray: g > 0 transit, g < 0 outside (non-transit or forbidden).
template <class Z>
struct Sample {
  double r = 0.0;
  double g = 0.0;          // the neck classifier's transit indicator; -1 where forbidden
  bool forbidden = false;  // energetically forbidden: no orbit, g carries no distance
  Z z = no_state<Z>();

  bool transit() const { return g > 0.0; }
};

// What one ray cost, and why it failed.
struct RayCost {
  std::string failure;
  int integrations = 0;
  int undecided = 0;
  int retries = 0;
};

// The rays of one problem: x(u, r) = center + r map u in the section's free coordinates. Dim 2
// (a 2-DOF problem's section) keeps the fixed-size arithmetic of the 2-DOF energy section;
// Eigen::Dynamic serves every N.
template <int Dim>
struct RayContext {
  using Point = Eigen::Matrix<double, Dim, 1>;
  using Map = Eigen::Matrix<double, Dim, Dim>;
  using Z = std::conditional_t<Dim == 2, State, VectorXd>;

  const EnergySection& section;
  const NeckClassifier& neck;
  const BisectionOptions& options;
  Point center;
  Map map;  // normalized (the linear trace is the unit sphere) -> free coordinates
  Sample<Z> center_sample;

  std::optional<Z> state(const Point& x) const {
    if constexpr (Dim == 2) {
      return section.state(x[0], x[1]);
    } else {
      return section.state(x);
    }
  }
};

// Classifies the point x at radius r of a ray; nothing if the orbit stays undecided after the
// retries with longer time limits (the ray then fails, the reason in cost->failure).
template <int Dim>
std::optional<Sample<typename RayContext<Dim>::Z>> probe(const RayContext<Dim>& ctx,
                                                         const typename RayContext<Dim>::Point& x,
                                                         double r, RayCost* cost) {
  Sample<typename RayContext<Dim>::Z> s;
  s.r = r;
  const auto z = ctx.state(x);
  if (!z) {  // energetically forbidden: no orbit of this energy here
    s.g = -1.0;
    s.forbidden = true;
    return s;
  }
  s.z = *z;
  std::string message;
  const std::optional<double> g = detail::classify_with_retries(
      ctx.neck, *z, ctx.options.undecided_retries, &cost->integrations, &cost->undecided,
      &cost->retries, &message);
  if (!g) {
    cost->failure = "undecided orbit at " + format_vector(x) + ": " + message;
    return std::nullopt;
  }
  s.g = *g;
  return s;
}

// The ray of unit direction u (ray_bracket.hpp on the points center + r map u): its point
// (ok = false with the reason where it failed) and its bracket, undecided orbits and retries.
template <int Dim>
BisectionRayPoint solve_ray(const RayContext<Dim>& ctx, const typename RayContext<Dim>::Point& u) {
  using Point = typename RayContext<Dim>::Point;
  BisectionRayPoint out;
  BoundaryPoint& p = out.point;
  p.direction = u;
  if constexpr (Dim == 2) {  // a failed 2-DOF ray keeps the origin as its point
    p.point = Eigen::Vector2d::Zero();
    p.state = State::Zero();
  }
  RayCost cost;
  const Point dir = ctx.map * u;
  try {
    auto probe_at = [&](double r) { return probe(ctx, Point(ctx.center + r * dir), r, &cost); };
    Sample<typename RayContext<Dim>::Z> inside, outside;
    const bool found = ctx.options.search == BoundarySearch::kSecant
                           ? detail::secant_bracket(ctx.options, ctx.center_sample, probe_at,
                                                    &inside, &outside, &cost.failure)
                           : detail::bisect_bracket(ctx.options, ctx.center_sample, probe_at,
                                                    &inside, &outside, &cost.failure);
    if (found) {
      p.ok = true;
      cost.failure.clear();
      p.radius = inside.r;
      out.ray.bracket = outside.r - inside.r;
      p.point = Point(ctx.center + inside.r * dir);
      p.state = inside.z;
    }
  } catch (const std::exception& e) {  // e.g. a ray leaving the neck: a failed ray, not a crash
    p.ok = false;
    cost.failure = e.what();
  }
  p.failure = cost.failure;
  p.integrations = cost.integrations;
  out.ray.undecided = cost.undecided;
  out.ray.retries = cost.retries;
  return out;
}

// Classifies the rays' start point; throws std::invalid_argument unless it transits.
template <int Dim>
RayCost classify_start(RayContext<Dim>* ctx) {
  RayCost check;
  const auto centre = probe(*ctx, ctx->center, 0.0, &check);
  if (!centre || !centre->transit()) {
    throw std::invalid_argument(
        "bisection_boundary: the start point " + format_vector(ctx->center) +
        " is not a transit orbit (" +
        (centre ? std::string("non-transit or energetically forbidden") : check.failure) + ")" +
        (centre ? std::string() : detail::undecided_hint(ctx->neck.half_width())));
  }
  ctx->center_sample = *centre;
  return check;
}

std::string empty_trace_reason(const TransitProblem& problem) {
  const PlanarTransit* planar = detail::planar_form(problem);
  return planar ? planar->linear_trace(8).reason : problem.linear_trace().reason;
}

// The neck of the rays' classifier: the options' own, or the problem's default width.
NeckOptions neck_for(const TransitProblem& problem, const BisectionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("bisection_boundary: " + error);
  if (!detail::planar_form(problem) && options.center) {
    throw std::invalid_argument(
        "bisection_boundary: options.center is a 2-DOF section point; the rays of an N-DOF "
        "problem start at the linear trace's centre");
  }
  if (!problem.reaches_section()) {
    throw std::invalid_argument("bisection_boundary needs a transit start point, but " +
                                empty_trace_reason(problem));
  }
  NeckOptions neck_options = options.neck;
  if (neck_options.half_width == 0.0) {
    neck_options.half_width = problem.neck(options.neck_factor).half_width;
  } else if (const double reach = problem.neck_reach().extent();
             !(neck_options.half_width > reach)) {
    throw std::invalid_argument(
        "bisection_boundary: the neck half width " + format_number(neck_options.half_width) +
        " does not contain the section: the neck coordinate reaches |xi| = " +
        format_number(reach) + " on the linear trace");
  }
  return neck_options;
}

}  // namespace

std::string to_string(BoundarySearch search) {
  return search == BoundarySearch::kSecant ? "secant" : "bisection";
}

bool BisectionOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (const std::string e = boundary_points_error(rays, 3, "rays"); !e.empty()) return fail(e);
  if (const std::string e = boundary_tolerance_error(tolerance, "tolerance"); !e.empty()) {
    return fail(e);
  }
  if (!(initial_radius > 0.0)) return fail("initial_radius must be > 0");
  if (!(expansion > 1.0)) return fail("expansion must be > 1");
  if (max_expansions < 0) return fail("max_expansions must be >= 0");
  if (threads < 0) return fail("threads must be >= 0");
  if (!(bracket_step > 0.0) || !std::isfinite(bracket_step)) {
    return fail("bracket_step must be a finite number > 0, got " + format_number(bracket_step));
  }
  if (undecided_retries < 0) {
    return fail("undecided_retries must be >= 0, got " + format_number(undecided_retries));
  }
  return true;
}

std::string bisection_report(const BoundarySummary& s, BoundarySearch search) {
  std::ostringstream out;
  out << "bisection: " << s.rays_ok << "/" << s.rays << " rays, " << s.integrations
      << " integrations (" << (s.rays_ok > 0 ? static_cast<double>(s.integrations) / s.rays : 0.0)
      << " per ray), " << s.undecided << " undecided, " << s.retries << " retried, "
      << to_string(search) << " to tolerance " << s.tolerance << ", " << s.threads << " threads, "
      << s.wall_seconds << " s wall, " << s.cpu_seconds << " s CPU";
  return out.str();
}

// The ray search, set up once: the neck classifier, the options, the rays' context of the
// problem's dimension and the start point's classification; the context refers to the members
// before it (Impl is never moved).
struct BisectionRaySearch::Impl {
  BisectionOptions options;
  NeckClassifier neck;
  std::optional<RayContext<2>> planar;                // a 2-DOF problem's rays
  std::optional<RayContext<Eigen::Dynamic>> general;  // an N-DOF problem's rays
  RayCost check;                                      // the start point's classification

  Impl(const TransitProblem& problem, const BisectionOptions& given)
      : options(given), neck(make_neck(problem, neck_for(problem, given))) {
    if (const PlanarTransit* p = detail::planar_form(problem)) {
      // Rays in the reference ellipse's normalized coordinates w = shape^(1/2) (uv - centre),
      // the same ones boundary_comparison.hpp and the 2-DOF manifold method use, so results
      // share angles.
      const Ellipse2& reference = p->reference();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
      planar.emplace(RayContext<2>{problem.energy_section(),
                                   neck,
                                   options,
                                   options.center.value_or(reference.center),
                                   eig.operatorInverseSqrt(),
                                   {}});
      check = classify_start(&*planar);
    } else {
      // Rays in the trace's principal normalized coordinates, E = axes diag(semi_axes).
      const HyperEllipsoid& trace = problem.linear_trace().ellipsoid;
      general.emplace(RayContext<Eigen::Dynamic>{problem.energy_section(),
                                                 neck,
                                                 options,
                                                 trace.center,
                                                 trace.axes * trace.semi_axes.asDiagonal(),
                                                 {}});
      check = classify_start(&*general);
    }
  }

  static NeckClassifier make_neck(const TransitProblem& problem, const NeckOptions& neck_options) {
    return NeckClassifier(problem.system(), problem.saddle(), neck_options);
  }

  int dimension() const { return planar ? 2 : static_cast<int>(general->center.size()); }
};

BisectionRaySearch::BisectionRaySearch(const TransitProblem& problem,
                                       const BisectionOptions& options)
    : impl_(std::make_unique<Impl>(problem, options)) {}

BisectionRaySearch::~BisectionRaySearch() = default;
BisectionRaySearch::BisectionRaySearch(BisectionRaySearch&&) noexcept = default;
BisectionRaySearch& BisectionRaySearch::operator=(BisectionRaySearch&&) noexcept = default;

BisectionRayPoint BisectionRaySearch::solve(double angle) const {
  if (!std::isfinite(angle)) {
    throw std::invalid_argument("bisection ray: the angle must be finite, got " +
                                format_number(angle));
  }
  if (dimension() != 2) {
    throw std::invalid_argument(
        "bisection ray: an angle places a ray on a section of 2 free coordinates; this one has " +
        format_number(dimension()) + " (give the ray's direction)");
  }
  const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
  BisectionRayPoint out =
      impl_->planar ? solve_ray(*impl_->planar, u) : solve_ray(*impl_->general, VectorXd(u));
  out.point.angle = angle;
  return out;
}

BisectionRayPoint BisectionRaySearch::solve(const VectorXd& direction) const {
  const double length = direction.norm();
  if (direction.size() != dimension() || !std::isfinite(length) || !(length > 0.0)) {
    throw std::invalid_argument("bisection ray: the direction must be a finite nonzero " +
                                format_number(dimension()) + "-vector, got " +
                                format_vector(direction));
  }
  // A unit direction (to round-off) is used as given: the boundary's own rays bit for bit.
  const bool unit = std::abs(length - 1.0) <= 1e-12;
  const VectorXd u = unit ? direction : VectorXd(direction / length);
  BisectionRayPoint out =
      impl_->planar ? solve_ray(*impl_->planar, Eigen::Vector2d(u)) : solve_ray(*impl_->general, u);
  if (u.size() == 2) {
    const double angle = std::atan2(u[1], u[0]);
    out.point.angle = angle < 0.0 ? angle + 2.0 * std::numbers::pi : angle;
  }
  return out;
}

int BisectionRaySearch::dimension() const {
  return impl_->dimension();
}
DirectionFrame BisectionRaySearch::frame() const {
  return impl_->planar ? DirectionFrame::kSymmetric : DirectionFrame::kPrincipal;
}
const BisectionOptions& BisectionRaySearch::options() const {
  return impl_->options;
}
double BisectionRaySearch::neck_half_width() const {
  return impl_->neck.half_width();
}
double BisectionRaySearch::time_limit() const {
  return impl_->neck.time_limit();
}
int BisectionRaySearch::start_integrations() const {
  return impl_->check.integrations;
}
int BisectionRaySearch::start_retries() const {
  return impl_->check.retries;
}

BisectionRayPoint bisection_ray(const TransitProblem& problem, double angle,
                                const BisectionOptions& options) {
  return BisectionRaySearch(problem, options).solve(angle);
}

namespace {

// The boundary of `rays` rays, ray(k) solving the k-th, in parallel threads; `result` has the
// reference of the rays' directions.
TransitBoundary solve_rays(const BisectionRaySearch& search,
                           const std::function<BisectionRayPoint(int)>& ray,
                           std::chrono::steady_clock::time_point start, std::clock_t cpu_start,
                           TransitBoundary result) {
  const BisectionOptions& options = search.options();
  std::vector<BisectionRayPoint> rays(static_cast<std::size_t>(options.rays));
  std::atomic<int> done{0};
  const int threads = detail::parallel_for(options.rays, options.threads, [&](int k) {
    rays[static_cast<std::size_t>(k)] = ray(k);
    if (options.progress) options.progress(++done, options.rays);
  });
  auto details = std::make_shared<BisectionDetails>();
  details->neck_half_width = search.neck_half_width();
  details->time_limit = search.time_limit();
  details->search = options.search;
  detail::finish_bisection_boundary(rays, options, threads, search.start_integrations(),
                                    search.start_retries(), start, cpu_start, std::move(details),
                                    &result);
  return result;
}

}  // namespace

TransitBoundary bisection_boundary(const TransitProblem& problem, const BisectionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const BisectionRaySearch search(problem, options);
  TransitBoundary result;
  if (const PlanarTransit* planar = detail::planar_form(problem)) {
    set_reference(&result, planar->reference());
    return solve_rays(
        search, [&](int k) { return search.solve(2.0 * std::numbers::pi * k / options.rays); },
        start, cpu_start, std::move(result));
  }
  result.reference = problem.linear_trace().ellipsoid;
  result.frame = DirectionFrame::kPrincipal;
  const std::vector<VectorXd> directions =
      sphere_directions(result.reference.dimension(), options.rays);
  return solve_rays(
      search, [&](int k) { return search.solve(directions[static_cast<std::size_t>(k)]); }, start,
      cpu_start, std::move(result));
}

namespace detail {

void finish_bisection_boundary(std::vector<BisectionRayPoint>& rays,
                               const BisectionOptions& options, int threads,
                               long start_integrations, int start_retries,
                               std::chrono::steady_clock::time_point start, std::clock_t cpu_start,
                               std::shared_ptr<BisectionDetails> details, TransitBoundary* result) {
  result->method = BoundaryMethod::kBisection;
  BoundarySummary& s = result->summary;
  s.rays = options.rays;
  s.threads = threads;
  s.tolerance = options.tolerance;
  s.integrations = start_integrations;
  s.retries = start_retries;
  for (BisectionRayPoint& r : rays) {
    s.integrations += r.point.integrations;
    s.undecided += r.ray.undecided;
    s.retries += r.ray.retries;
    (r.point.ok ? s.rays_ok : s.rays_failed) += 1;
    result->points.push_back(std::move(r.point));
    details->rays.push_back(r.ray);
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  result->stop = s.rays_failed == 0 ? BoundaryStop::kComplete : BoundaryStop::kPartial;
  result->message = bisection_report(s, options.search);
  result->bisection = std::move(details);
}

}  // namespace detail
}  // namespace escape
