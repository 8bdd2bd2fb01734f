#include "escape/manifolds/bisection_boundary_n.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <optional>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/manifolds/format_vector.hpp"
#include "parallel_for.hpp"
#include "ray_bracket.hpp"

namespace escape {
namespace {

using Eigen::VectorXd;

// One classified point of a ray: g > 0 transit, g < 0 outside (non-transit or forbidden).
struct Sample {
  double r = 0.0;
  double g = 0.0;          // the transit indicator; -1 where forbidden
  bool forbidden = false;  // energetically forbidden: no orbit, g carries no distance
  VectorXd z;

  bool transit() const { return g > 0.0; }
};

struct RayCost {
  std::string failure;
  int integrations = 0;
  int undecided = 0;
  int retries = 0;
};

struct Context {
  const EnergySection& section;
  const NeckClassifier& neck;
  const BisectionOptions& options;
  VectorXd center;
  Eigen::MatrixXd map;  // E = axes diag(semi_axes): normalized -> free coordinates
};

// Classifies the point x; nothing if the orbit stays undecided after the retries.
std::optional<Sample> probe(const Context& ctx, const VectorXd& x, double r, RayCost* cost) {
  Sample s;
  s.r = r;
  const std::optional<VectorXd> z = ctx.section.state(x);
  if (!z) {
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

// One ray of direction u: its point (ok = false with the reason where it failed) and its
// bracket, undecided orbits and retries.
BisectionRayPoint solve_ray(const Context& ctx, const Sample& center, const VectorXd& u) {
  BisectionRayPoint out;
  BoundaryPoint& p = out.point;
  p.direction = u;
  RayCost cost;
  const VectorXd dir = ctx.map * u;
  try {
    auto probe_at = [&](double r) { return probe(ctx, VectorXd(ctx.center + r * dir), r, &cost); };
    Sample inside, outside;
    const bool found = ctx.options.search == BoundarySearch::kSecant
                           ? detail::secant_bracket(ctx.options, center, probe_at, &inside,
                                                    &outside, &cost.failure)
                           : detail::bisect_bracket(ctx.options, center, probe_at, &inside,
                                                    &outside, &cost.failure);
    if (found) {
      p.ok = true;
      cost.failure.clear();
      p.radius = inside.r;
      out.ray.bracket = outside.r - inside.r;
      p.point = ctx.center + inside.r * dir;
      p.state = inside.z;
    }
  } catch (const std::exception& e) {  // e.g. a ray leaving the neck: a failed ray
    p.ok = false;
    cost.failure = e.what();
  }
  p.failure = cost.failure;
  p.integrations = cost.integrations;
  out.ray.undecided = cost.undecided;
  out.ray.retries = cost.retries;
  return out;
}

NeckOptions neck_for(const TransitProblemN& problem, const BisectionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("bisection_boundary (N DOF): " + error);
  if (options.center) {
    throw std::invalid_argument(
        "bisection_boundary (N DOF): options.center is a 2-DOF section point; the N-DOF rays "
        "start at the linear trace's centre");
  }
  if (!problem.reaches_section()) {
    throw std::invalid_argument("bisection_boundary (N DOF) needs a transit start point, but " +
                                problem.linear_trace().reason);
  }
  NeckOptions neck_options = options.neck;
  if (neck_options.half_width == 0.0) {
    neck_options.half_width = problem.neck(options.neck_factor).half_width;
  } else if (const double reach = problem.neck_reach().extent();
             !(neck_options.half_width > reach)) {
    throw std::invalid_argument(
        "bisection_boundary (N DOF): the neck half width " +
        format_number(neck_options.half_width) +
        " does not contain the section: the neck coordinate reaches |xi| = " +
        format_number(reach) + " on the linear trace");
  }
  return neck_options;
}

}  // namespace

// The ray search, set up once: ctx refers to the members before it (Impl is never moved).
struct BisectionRaySearchN::Impl {
  BisectionOptions options;
  NeckClassifier neck;
  Context ctx;
  RayCost check;  // the start point's classification
  Sample centre;

  Impl(const TransitProblemN& problem, const BisectionOptions& given, NeckOptions neck_options)
      : options(given),
        neck(problem.system(), problem.saddle(), neck_options),
        ctx{problem.energy_section(), neck, options, problem.linear_trace().ellipsoid.center,
            problem.linear_trace().ellipsoid.axes *
                problem.linear_trace().ellipsoid.semi_axes.asDiagonal()} {}
};

BisectionRaySearchN::BisectionRaySearchN(const TransitProblemN& problem,
                                         const BisectionOptions& options)
    : impl_(std::make_unique<Impl>(problem, options, neck_for(problem, options))) {
  const Context& ctx = impl_->ctx;
  RayCost& check = impl_->check;
  const std::optional<Sample> centre = probe(ctx, ctx.center, 0.0, &check);
  if (!centre || !centre->transit()) {
    throw std::invalid_argument(
        "bisection_boundary (N DOF): the start point " + format_vector(ctx.center) +
        " is not a transit orbit (" +
        (centre ? std::string("non-transit or energetically forbidden") : check.failure) + ")" +
        (centre ? std::string() : detail::undecided_hint(ctx.neck.half_width())));
  }
  impl_->centre = *centre;
}

BisectionRaySearchN::~BisectionRaySearchN() = default;
BisectionRaySearchN::BisectionRaySearchN(BisectionRaySearchN&&) noexcept = default;
BisectionRaySearchN& BisectionRaySearchN::operator=(BisectionRaySearchN&&) noexcept = default;

BisectionRayPoint BisectionRaySearchN::solve(const VectorXd& direction) const {
  const Context& ctx = impl_->ctx;
  const double length = direction.norm();
  if (direction.size() != ctx.center.size() || !std::isfinite(length) || !(length > 0.0)) {
    throw std::invalid_argument("bisection ray (N DOF): the direction must be a finite nonzero " +
                                format_number(ctx.center.size()) + "-vector, got " +
                                format_vector(direction));
  }
  // A unit direction (to round-off) is used as given: the boundary's own rays bit for bit.
  const bool unit = std::abs(length - 1.0) <= 1e-12;
  return solve_ray(ctx, impl_->centre, unit ? direction : VectorXd(direction / length));
}

const BisectionOptions& BisectionRaySearchN::options() const {
  return impl_->options;
}
double BisectionRaySearchN::neck_half_width() const {
  return impl_->neck.half_width();
}
double BisectionRaySearchN::time_limit() const {
  return impl_->neck.time_limit();
}
int BisectionRaySearchN::start_integrations() const {
  return impl_->check.integrations;
}
int BisectionRaySearchN::start_retries() const {
  return impl_->check.retries;
}

TransitBoundary bisection_boundary(const TransitProblemN& problem,
                                   const BisectionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const BisectionRaySearchN search(problem, options);
  const HyperEllipsoid& reference = problem.linear_trace().ellipsoid;
  const std::vector<VectorXd> directions = sphere_directions(reference.dimension(), options.rays);
  std::vector<BisectionRayPoint> rays(directions.size());
  std::atomic<int> done{0};
  const int threads = detail::parallel_for(options.rays, options.threads, [&](int k) {
    const auto i = static_cast<std::size_t>(k);
    rays[i] = search.solve(directions[i]);
    if (options.progress) options.progress(++done, options.rays);
  });

  TransitBoundary result;
  result.reference = reference;
  result.frame = DirectionFrame::kPrincipal;
  auto details = std::make_shared<BisectionDetails>();
  details->neck_half_width = search.neck_half_width();
  details->time_limit = search.time_limit();
  details->search = options.search;
  detail::finish_bisection_boundary(rays, options, threads, search.start_integrations(),
                                    search.start_retries(), start, cpu_start, std::move(details),
                                    &result);
  return result;
}

}  // namespace escape
