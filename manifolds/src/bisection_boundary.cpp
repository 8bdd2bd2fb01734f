#include "escape/manifolds/bisection_boundary.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/manifolds/boundary_limits.hpp"
#include "parallel_for.hpp"
#include "ray_bracket.hpp"

namespace escape {
namespace {

// A ray as it is searched: its point and what it cost.
struct RaySearch {
  double angle = 0.0;
  bool ok = false;
  std::string failure;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  State state = State::Zero();
  double radius = 0.0;
  double bracket = 0.0;
  int integrations = 0;
  int undecided = 0;
  int retries = 0;
};

// One classified point of a ray: g > 0 transit, g < 0 outside (non-transit or forbidden).
struct Sample {
  double r = 0.0;
  double g = 0.0;          // the neck classifier's transit indicator; -1 where forbidden
  bool forbidden = false;  // energetically forbidden: no orbit, g carries no distance
  State z = State::Zero();

  bool transit() const { return g > 0.0; }
};

struct RayContext {
  const EnergySection& section;
  const NeckClassifier& neck;
  const BisectionOptions& options;
  Eigen::Vector2d center;
  Eigen::Matrix2d map;  // reference units -> section coordinates
  Sample center_sample;
};

// Classifies the point at radius r of the ray with direction `dir`; nothing if the orbit
// stays undecided after the retries with longer time limits (the ray then fails).
std::optional<Sample> probe(const RayContext& ctx, const Eigen::Vector2d& uv, double r,
                            RaySearch* ray) {
  Sample s;
  s.r = r;
  const std::optional<State> z = ctx.section.state(uv[0], uv[1]);
  if (!z) {  // energetically forbidden: no orbit of this energy here
    s.g = -1.0;
    s.forbidden = true;
    return s;
  }
  s.z = *z;
  std::string message;
  const std::optional<double> g =
      detail::classify_with_retries(ctx.neck, *z, ctx.options.undecided_retries, &ray->integrations,
                                    &ray->undecided, &ray->retries, &message);
  if (!g) {
    ray->failure = "undecided orbit at (" + format_number(uv[0]) + ", " + format_number(uv[1]) +
                   "): " + message;
    return std::nullopt;
  }
  s.g = *g;
  return s;
}

void finish_ray(const RayContext& ctx, const Eigen::Vector2d& dir, const Sample& inside,
                const Sample& outside, RaySearch* ray) {
  ray->ok = true;
  ray->failure.clear();
  ray->radius = inside.r;
  ray->bracket = outside.r - inside.r;
  ray->point = ctx.center + inside.r * dir;
  ray->state = inside.z;
}

// The ray's search (ray_bracket.hpp) on the points centre + r dir of the section.
void search_ray(const RayContext& ctx, const Eigen::Vector2d& dir, RaySearch* ray) {
  auto probe_at = [&](double r) {
    return probe(ctx, Eigen::Vector2d(ctx.center + r * dir), r, ray);
  };
  Sample inside, outside;
  const bool found = ctx.options.search == BoundarySearch::kSecant
                         ? detail::secant_bracket(ctx.options, ctx.center_sample, probe_at, &inside,
                                                  &outside, &ray->failure)
                         : detail::bisect_bracket(ctx.options, ctx.center_sample, probe_at, &inside,
                                                  &outside, &ray->failure);
  if (found) finish_ray(ctx, dir, inside, outside, ray);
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

// The ray search, set up once: the neck classifier, the options and the start point's
// classification; ctx refers to the members before it (Impl is never moved).
struct BisectionRaySearch::Impl {
  BisectionOptions options;
  NeckClassifier neck;
  RayContext ctx;
  RaySearch check;  // the start point's classification

  Impl(const TransitProblem& problem, const BisectionOptions& given, NeckOptions neck_options)
      : options(given),
        neck(problem.system(), problem.saddle(), neck_options),
        ctx{problem.energy_section(),    neck,    options, Eigen::Vector2d::Zero(),
            Eigen::Matrix2d::Identity(), Sample{}} {}
};

namespace {

NeckOptions neck_for(const TransitProblem& problem, const BisectionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("bisection_boundary: " + error);
  if (!problem.reaches_section()) {
    throw std::invalid_argument("bisection_boundary needs a transit start point, but " +
                                problem.linear_trace(8).reason);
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

BisectionRaySearch::BisectionRaySearch(const TransitProblem& problem,
                                       const BisectionOptions& options)
    : impl_(std::make_unique<Impl>(problem, options, neck_for(problem, options))) {
  const Ellipse2& reference = problem.reference();
  RayContext& ctx = impl_->ctx;
  // Rays in the reference's normalized coordinates w = shape^(1/2) (uv - centre), the same
  // ones boundary_comparison.hpp and the manifold method use, so results share angles.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
  ctx.center = options.center.value_or(reference.center);
  ctx.map = eig.operatorInverseSqrt();
  RaySearch& check = impl_->check;
  const std::optional<Sample> centre = probe(ctx, ctx.center, 0.0, &check);
  if (!centre || !centre->transit()) {
    throw std::invalid_argument(
        "bisection_boundary: the start point (" + format_number(ctx.center[0]) + ", " +
        format_number(ctx.center[1]) + ") is not a transit orbit (" +
        (centre ? std::string("non-transit or energetically forbidden") : check.failure) + ")" +
        (centre ? std::string() : detail::undecided_hint(ctx.neck.half_width())));
  }
  ctx.center_sample = *centre;
}

BisectionRaySearch::~BisectionRaySearch() = default;
BisectionRaySearch::BisectionRaySearch(BisectionRaySearch&&) noexcept = default;
BisectionRaySearch& BisectionRaySearch::operator=(BisectionRaySearch&&) noexcept = default;

BisectionRayPoint BisectionRaySearch::solve(double angle) const {
  if (!std::isfinite(angle)) {
    throw std::invalid_argument("bisection ray: the angle must be finite, got " +
                                format_number(angle));
  }
  const RayContext& ctx = impl_->ctx;
  RaySearch ray;
  ray.angle = angle;
  const Eigen::Vector2d dir = ctx.map * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  try {
    search_ray(ctx, dir, &ray);
  } catch (const std::exception& e) {  // e.g. a ray leaving the neck: a failed ray, not a crash
    ray.ok = false;
    ray.failure = e.what();
  }
  BisectionRayPoint out;
  BoundaryPoint& p = out.point;
  p.ok = ray.ok;
  p.failure = ray.failure;
  p.direction = Eigen::Vector2d(std::cos(angle), std::sin(angle));
  p.angle = angle;
  p.point = ray.point;
  p.state = ray.state;
  p.radius = ray.radius;
  p.integrations = ray.integrations;
  out.ray = {ray.bracket, ray.undecided, ray.retries};
  return out;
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

TransitBoundary bisection_boundary(const TransitProblem& problem, const BisectionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const BisectionRaySearch search(problem, options);

  std::vector<BisectionRayPoint> rays(static_cast<std::size_t>(options.rays));
  std::atomic<int> done{0};
  const int threads = detail::parallel_for(options.rays, options.threads, [&](int k) {
    rays[static_cast<std::size_t>(k)] = search.solve(2.0 * std::numbers::pi * k / options.rays);
    if (options.progress) options.progress(++done, options.rays);
  });

  auto details = std::make_shared<BisectionDetails>();
  details->neck_half_width = search.neck_half_width();
  details->time_limit = search.time_limit();
  details->search = options.search;
  TransitBoundary result;
  set_reference(&result, problem.reference());
  detail::finish_bisection_boundary(rays, options, threads, search.start_integrations(),
                                    search.start_retries(), start, cpu_start, std::move(details),
                                    &result);
  return result;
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
