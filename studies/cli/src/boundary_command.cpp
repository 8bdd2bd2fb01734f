// escape boundary: the boundary of transit orbits on a section at energy h: the nonlinear
// one by bisection along rays (manifolds/bisection_boundary.hpp) or as the stable manifold
// of the saddle cut by the energy and the section (manifolds/stable_manifold_boundary.hpp),
// or the linear trace; as JSON (default) or the boundary points as CSV. The JSON of the
// nonlinear methods adds the worst case of the linear picture: the boundary points farthest
// from and nearest to the linear trace, located between the rays (manifolds/linear_error.hpp).

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/transition.hpp"
#include "escape/core/format.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/linear_error.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape::cli {
namespace {

constexpr const char* kMethodNames = "bisection, manifold, ellipsoid, linear";

BoundaryMethod parse_method(const std::string& text) {
  try {
    return parse_boundary_method(text);
  } catch (const std::invalid_argument&) {
    std::string message("--method must be one of: ");
    message += kMethodNames;
    message += text.empty() ? std::string(" (required)") : "; got '" + text + "'";
    throw UsageError(message);
  }
}

struct BoundaryArguments {
  std::string method;
  int rays = 128;
  std::optional<int> points;  // --points, the same as --rays
  double tolerance = 1e-10;
  int threads = 0;  // 0: all hardware threads
  std::optional<double> neck_width;
  std::optional<double> time_limit;
  bool no_worst_case = false;
  std::string start_surface = "flights";
};

po::options_description boundary_options(BoundaryArguments& arguments) {
  po::options_description options("Boundary options");
  auto add = options.add_options();
  add("method", po::value(&arguments.method)->value_name("M"),
      "'bisection' (the nonlinear boundary: bisection along rays on the full flow), 'manifold' "
      "(the nonlinear boundary as the saddle's stable manifold cut by the energy and the "
      "section: shooting and pseudo-arclength continuation; damped saddles only), 'ellipsoid' "
      "(the nonlinear transition ellipsoid W^s ∩ {E = h} cut by the section meridian by "
      "meridian; damped saddles only) or 'linear' (the linear trace, as `escape transition` "
      "gives it) (required)");
  add("rays", po::value(&arguments.rays)->value_name("N"),
      "number of rays (bisection, manifold), meridians (ellipsoid) or trace points (linear), "
      "N >= 3 (default: 128)");
  add("points", po::value<int>()->value_name("N"), "the same as --rays");
  add("tol", po::value(&arguments.tolerance)->value_name("TOL"),
      "bisection: tolerance along each ray, relative to the linear trace's size (the distance "
      "from the centre to the trace along the ray); manifold: Newton tolerance on the energy "
      "(relative to h) and on the ray angle; TOL > 0 (default: 1e-10)");
  add("threads", po::value(&arguments.threads)->value_name("N"),
      "threads for the rays, N >= 1 (default: all hardware threads; the manifold method's "
      "start and trace are sequential, its rays parallel)");
  add("neck-width", po::value<double>()->value_name("W"),
      "half width w of the neck |xi| < w, in units of the neck position coordinate xi; it must "
      "contain the section (default: 5 x the largest |xi| on the linear trace)");
  add("time-limit", po::value<double>()->value_name("T"),
      "bisection: integration time after which an orbit still in the neck is undecided; "
      "manifold, ellipsoid: limit of each backward flight; T > 0 (default: 60 / lambda; "
      "manifold, ellipsoid: 4 tau + 20 / beta2)");
  add("start-surface", po::value(&arguments.start_surface)->value_name("S"),
      "manifold: 'flights' (backward flights from the quadratic graph of W^s, start points "
      "refined onto it; the summary reports their start and trace) or 'parameterization' "
      "(rays solved on a high-order parameterization of W^s without flights where its error "
      "estimate trusts it, the others flown from it: much faster; the summary's "
      "parameterization object reports it) (default: flights)");
  add("no-worst-case", po::bool_switch(&arguments.no_worst_case),
      "JSON of the nonlinear methods: do not locate the worst case of the linear picture "
      "(worst_case and comparison.max_distance_linear are then null)");
  return options;
}

// An option given for a method that does not use it is an error, not ignored.
void reject_unused_options(BoundaryMethod method, const po::variables_map& vm) {
  struct Unused {
    const char* option;
    bool applies;
    std::string why;
  };
  const bool linear = method == BoundaryMethod::kLinear;
  const bool ellipsoid = method == BoundaryMethod::kEllipsoid;
  const Unused options[] = {
      {"tol", !linear && !ellipsoid,
       linear ? "the linear trace is closed-form: nothing is iterated"
              : "the ellipsoid's meridians are solved to their own angle, section and chord "
                "tolerances"},
      {"threads", !linear, "the linear trace is closed-form: no rays are solved"},
      {"time-limit", !linear, "the linear trace integrates no orbits"},
      {"neck-width", method == BoundaryMethod::kBisection,
       linear ? "the linear trace classifies no orbits"
              : "the " + to_string(method) + " method classifies no orbits"},
      {"no-worst-case", !linear, "the linear trace has no distance from itself to locate"},
      {"start-surface", method == BoundaryMethod::kManifold,
       "only the manifold method starts its flights on a surface of W^s"},
  };
  for (const Unused& option : options) {
    // A switch is in vm unless given too, as its default.
    if (!option.applies && vm.count(option.option) != 0 && !vm[option.option].defaulted()) {
      const std::string name = option.option;
      throw std::invalid_argument(
          "--" + name +
          (name == "neck-width" ? std::string(" applies to --method bisection only (")
                                : " does not apply to --method " + to_string(method) + " (") +
          option.why + ")");
    }
  }
}

void validate_boundary_arguments(BoundaryArguments& arguments, const po::variables_map& vm) {
  if (vm.count("points") != 0) {
    const int points = vm["points"].as<int>();
    if (vm.count("rays") != 0 && points != arguments.rays) {
      throw std::invalid_argument("--points " + format_number(points) + " and --rays " +
                                  format_number(arguments.rays) +
                                  " disagree (they are the same option)");
    }
    arguments.rays = points;
  }
  if (arguments.rays < 3) {
    throw std::invalid_argument("--rays (--points) must be >= 3, got " +
                                format_number(arguments.rays));
  }
  if (!std::isfinite(arguments.tolerance) || !(arguments.tolerance > 0.0)) {
    throw std::invalid_argument("--tol must be > 0, got " + format_number(arguments.tolerance));
  }
  if (vm.count("threads") != 0 && arguments.threads < 1) {
    throw std::invalid_argument("--threads must be >= 1, got " + format_number(arguments.threads));
  }
  if (vm.count("neck-width") != 0) {
    const double w = vm["neck-width"].as<double>();
    if (!std::isfinite(w) || !(w > 0.0)) {
      throw std::invalid_argument("--neck-width must be > 0, got " + format_number(w));
    }
    arguments.neck_width = w;
  }
  if (vm.count("time-limit") != 0) {
    const double t = vm["time-limit"].as<double>();
    if (!std::isfinite(t) || !(t > 0.0)) {
      throw std::invalid_argument("--time-limit must be > 0, got " + format_number(t));
    }
    arguments.time_limit = t;
  }
}

// The linear trace's ellipse, with `empty` (and `reason` when empty; then the ellipse
// fields are null).
Json json_linear_trace(const TransitProblem& problem) {
  Json out = Json{{"empty", !problem.reaches_section()}};
  if (!problem.reaches_section()) {
    out["reason"] = problem.linear_trace(8).reason;
    for (const char* key : {"center", "semi_axes", "angle", "area"}) out[key] = nullptr;
    return out;
  }
  out.update(json_ellipse(problem.reference()));
  return out;
}

// The linear trace at the rays' directions from the centre: the point of the reference
// ellipse on the half-line from its centre through each boundary point, so that both
// polygons are compared vertex for vertex (at the same discretization).
Curve linear_at_rays(const Curve& boundary, const Ellipse2& reference) {
  Curve out;
  for (const Eigen::Vector2d& p : boundary) {
    const Eigen::Vector2d d = p - reference.center;
    const double level = d.dot(reference.shape * d);
    if (level > 0.0) out.emplace_back(reference.center + d / std::sqrt(level));
  }
  return out;
}

// The boundary against the linear trace at the same ray directions (null when a boundary
// point sits at the centre: no direction to compare).
Json json_comparison_with_linear(const Curve& points, const Ellipse2& reference) {
  const Curve linear = linear_at_rays(points, reference);
  if (linear.size() != points.size()) return nullptr;
  const BoundaryComparison comparison = compare_boundaries(points, linear, reference);
  return Json{
      {"relative_hausdorff", comparison.relative_hausdorff},
      {"relative_area_linear", comparison.relative_area_second},
      {"relative_area_boundary", comparison.relative_area_first},
      {"relative_area_overlap", comparison.relative_area_overlap},
  };
}

// The summary keys every method has, then the method's own. `rays` as asked for (an empty
// linear trace has no points, and no failed rays either).
Json json_summary(const TransitBoundary& b, int rays) {
  const bool linear = b.method == BoundaryMethod::kLinear;
  Json out = Json{
      {"rays", rays},
      {"rays_ok", b.points_ok()},
      {"rays_failed", linear ? 0 : rays - b.points_ok()},
      {"integrations", b.cost.integrations},
      {"undecided", b.bisection ? b.bisection->summary.undecided : 0},
      {"wall_time", b.cost.wall_seconds},
      {"threads", b.cost.threads},
      {"tolerance", b.method == BoundaryMethod::kBisection || b.method == BoundaryMethod::kManifold
                        ? Json(b.tolerance)
                        : Json(nullptr)},
      {"stop", to_string(b.stop)},
  };
  if (b.manifold) {
    const ManifoldBoundarySummary& s = b.manifold->summary;
    out["integrations"] = s.integrations;  // the variational shots (refinements below)
    out["newton_iterations"] = s.newton_iterations;
    out["closed"] = s.closed;
    out["forward_time"] = s.forward_time;
    out["start"] = Json{{"azimuth", s.start_azimuth},
                        {"scale", s.start_scale},
                        {"linear_azimuth", s.linear_azimuth},
                        {"shots", s.start_iterations},
                        {"azimuths_tried", s.start_attempts}};
    out["trace"] =
        Json{{"steps", s.trace_steps}, {"rejected", s.trace_rejected}, {"stop", s.trace_message}};
    out["refinement"] = Json{{"refined", s.refined},
                             {"forward_flights", s.refinement_integrations},
                             {"max_correction", s.max_refinement}};
    out["parameterization"] = s.parameterization_order == 0 && s.parameterization_message.empty()
                                  ? Json(nullptr)
                                  : Json{{"order", s.parameterization_order},
                                         {"build_time", s.parameterization_seconds},
                                         {"points_on_it", s.chart_points},
                                         {"newton_iterations", s.chart_newton_iterations},
                                         {"error_estimate", s.chart_error},
                                         {"flights_start_on_it", s.start_on_parameterization},
                                         {"message", s.parameterization_message}};
  }
  if (b.ellipsoid) {
    const EllipsoidTraceSummary& s = b.ellipsoid->summary;
    out["closed"] = s.closed;
    out["max_section_residual"] = s.max_section_residual;
    out["max_energy_residual"] = s.max_energy_residual;
    out["toward_saddle_fraction"] = s.toward_saddle_fraction;
  }
  return out;
}

// A nonlinear boundary with too few points to be a curve is a failure, with the first
// reason; a partial one is a warning.
void check_points(const CommandContext& context, const TransitBoundary& b, TraceFormat format) {
  const int ok = b.points_ok();
  const int count = static_cast<int>(b.points.size());
  if (ok < 3) {
    std::string message = to_string(b.method) + " found only " + format_number(ok) + " of " +
                          format_number(count) + " boundary points";
    if (b.stop != BoundaryStop::kComplete && b.stop != BoundaryStop::kPartial) {
      message += " (" + (b.manifold ? b.manifold->summary.trace_message : b.message) + ")";
    }
    for (const BoundaryPoint& p : b.points) {
      if (!p.ok) {
        message += "; first failure (ray at angle " + format_number(p.angle) + "): " + p.failure;
        break;
      }
    }
    throw std::runtime_error(message);
  }
  if (ok < count) {
    context.err << "escape: warning: " << count - ok << " of " << count << " rays failed";
    if (b.bisection) context.err << " (" << b.bisection->summary.undecided << " undecided orbits)";
    context.err << "; their points are left out"
                << (format == TraceFormat::kJson ? " (see failed_rays)" : "") << "\n";
  }
}

// The options of the bisection rays: the boundary's own for --method bisection (with the
// checks of --neck-width), otherwise the refinement's of the worst case: --tol and
// --threads only (--time-limit and --neck-width are the other methods' own or rejected).
BisectionOptions bisection_options(const TransitProblem& problem, BoundaryMethod method,
                                   const BoundaryArguments& arguments) {
  BisectionOptions options;
  options.rays = arguments.rays;
  options.tolerance = arguments.tolerance;
  options.threads = arguments.threads;
  if (method != BoundaryMethod::kBisection) return options;
  const NeckReach xi = problem.neck_reach();
  options.neck.time_limit = arguments.time_limit.value_or(0.0);  // 0: the library's default
  if (arguments.neck_width) {
    if (!(*arguments.neck_width > xi.extent())) {
      throw std::invalid_argument(
          "--neck-width " + format_number(*arguments.neck_width) +
          " does not contain the section: the neck coordinate reaches |xi| = " +
          format_number(xi.extent()) + " on the linear trace (the default half width is " +
          format_number(TransitProblem::kNeckWidthFactor * xi.extent()) + ")");
    }
    options.neck.half_width = *arguments.neck_width;
  } else if (!(xi.extent() > 0.0)) {
    throw std::invalid_argument(
        "the section lies on the saddle's dividing surface xi = 0; give --neck-width");
  }
  return options;
}

// One boundary of the problem by `method`, with the command's options.
TransitBoundary compute(const CommandContext& context, const TransitionSetup& setup,
                        BoundaryMethod method, const BoundaryArguments& arguments) {
  const TransitProblem& problem = setup.problem;
  if (method == BoundaryMethod::kLinear) return linear_boundary(problem, arguments.rays);
  if (!problem.reaches_section()) {
    throw std::invalid_argument(
        to_string(method) + " needs a transit start point, but the linear trace is empty (" +
        problem.linear_trace(8).reason +
        "); `escape boundary --method linear` reports the empty trace as a result");
  }
  if (method == BoundaryMethod::kBisection) {
    const NeckReach xi = problem.neck_reach();
    if (xi.crosses()) {
      context.err << "escape: warning: the section crosses the saddle's dividing surface xi = 0 "
                     "(xi from "
                  << format_number(xi.min) << " to " << format_number(xi.max)
                  << " on the linear trace): its orbits start on both sides of the neck and a "
                     "transit either way counts\n";
    }
    return bisection_boundary(problem, bisection_options(problem, method, arguments));
  }
  if (method == BoundaryMethod::kManifold) {
    ManifoldBoundaryOptions options;
    options.points = arguments.rays;
    options.tolerance = arguments.tolerance;
    options.time_limit = arguments.time_limit.value_or(0.0);  // 0: the library's default
    options.threads = arguments.threads;
    if (arguments.start_surface == "flights") {
      options.start_surface = StartSurface::kQuadraticGraph;
    } else if (arguments.start_surface == "parameterization") {
      options.start_surface = StartSurface::kParameterization;
    } else {
      throw UsageError("--start-surface must be 'flights' or 'parameterization', got '" +
                       arguments.start_surface + "'");
    }
    return stable_manifold_boundary(problem, options);
  }
  NonlinearEllipsoidOptions options;
  options.time_limit = arguments.time_limit.value_or(0.0);
  options.threads = arguments.threads;
  return nonlinear_ellipsoid_boundary(problem, arguments.rays, options);
}

Json json_extremum(const LinearErrorExtremum& e) {
  Json out = Json{{"found", e.found}};
  if (e.found) {
    out["angle"] = e.point.angle;
    out["radius"] = e.point.radius;
    out["distance"] = e.distance;
    out["signed"] = e.signed_distance;
    out["section_distance"] = e.section_distance;
    out["point"] = json_matrix(e.point.point);
    out["state"] = json_matrix(e.point.state);
  } else {
    for (const char* key :
         {"angle", "radius", "distance", "signed", "section_distance", "point", "state"}) {
      out[key] = nullptr;
    }
  }
  out["sampled_distance"] = e.sampled_distance;
  out["bracket"] = Json::array({e.lower, e.upper});
  out["candidates"] = e.candidates;
  out["evaluations"] = e.evaluations;
  out["stop"] = to_string(e.stop);
  if (!e.converged()) out["reason"] = e.message;
  return out;
}

Json json_worst_case(const LinearErrorSummary& s) {
  return Json{{"farthest", json_extremum(s.farthest)},
              {"nearest", json_extremum(s.nearest)},
              {"optimizer", Json{{"algorithm", s.algorithm},
                                 {"samples", s.samples},
                                 {"filled", s.filled},
                                 {"evaluations", s.evaluations},
                                 {"integrations", s.integrations},
                                 {"angle_tolerance", s.angle_tolerance},
                                 {"radius_tolerance", s.radius_tolerance},
                                 {"converged", s.converged()},
                                 {"stop", to_string(s.stop())},
                                 {"wall_time", s.wall_seconds}}}};
}

// The worst case of the linear picture from the boundary's rays, each ray solved by
// bisection (the nonlinear truth, whichever method made the boundary); nothing, with a
// warning, where the bisection cannot start (its start point, the trace's centre, does not
// transit).
std::optional<LinearErrorSummary> worst_case(const CommandContext& context,
                                             const TransitionSetup& setup, BoundaryMethod method,
                                             const BoundaryArguments& arguments,
                                             const TransitBoundary& b) {
  LinearErrorOptions options;
  options.bisection = bisection_options(setup.problem, method, arguments);
  try {
    return locate_linear_error(setup.problem, b, options);
  } catch (const std::invalid_argument& e) {
    context.err << "escape: warning: the worst case of the linear picture was not located: "
                << e.what() << "\n";
    return std::nullopt;
  }
}

int write_boundary(const CommandContext& context, const TransitionSetup& setup,
                   BoundaryMethod method, const BoundaryArguments& arguments, TraceFormat format,
                   JsonStyle style) {
  const TransitBoundary b = compute(context, setup, method, arguments);
  const bool linear = method == BoundaryMethod::kLinear;
  if (!linear) check_points(context, b, format);
  // The ellipsoid's meridians are not rays: its curve is its points by angle.
  const Curve points = method == BoundaryMethod::kEllipsoid ? b.ordered_curve() : b.curve();
  if (format == TraceFormat::kCsv) {
    if (linear && b.stop == BoundaryStop::kEmpty) {
      context.err << "escape: note: empty trace: " << b.message << "\n";
    }
    require_finite_output(json_points(points), setup.energy());
    write_points_csv(context.out, setup.section(), points);
    return kExitSuccess;
  }
  Json out = Json{{"method", to_string(method)}};
  out.update(transition_header_json(setup));
  if (b.bisection) {
    out["neck"] =
        Json{{"half_width", b.bisection->neck_half_width}, {"time_limit", b.bisection->time_limit}};
  }
  out["points"] = json_points(points);
  out["summary"] = json_summary(b, arguments.rays);
  Json failed = Json::array();
  for (const BoundaryPoint& p : b.points) {
    if (!p.ok) failed.push_back(Json{{"angle", p.angle}, {"reason", p.failure}});
  }
  out["failed_rays"] = std::move(failed);
  out["linear_trace"] = json_linear_trace(setup.problem);
  if (!linear) {
    std::optional<LinearErrorSummary> worst;
    if (!arguments.no_worst_case) worst = worst_case(context, setup, method, arguments, b);
    Json comparison = json_comparison_with_linear(points, setup.problem.reference());
    const bool located = worst && worst->farthest.found;
    if (comparison.is_object()) {
      // The largest |r - 1| read off the points, and located between them.
      comparison["max_distance_rays"] = max_radial_distance(b.radii());
      comparison["max_distance_linear"] = located ? Json(worst->farthest.distance) : Json(nullptr);
    }
    out["comparison"] = std::move(comparison);
    out["worst_case"] = worst ? json_worst_case(*worst) : Json(nullptr);
  }
  require_finite_output(out, setup.energy());
  write_json(context.out, out, style);
  return kExitSuccess;
}

}  // namespace

int run_boundary(const CommandContext& context) {
  ModelArguments model;
  EnergyArguments energy;
  SectionArguments section;
  BoundaryArguments boundary;
  TraceOutputArguments output;
  const std::optional<po::variables_map> vm = parse_command_line(
      context, {model_options(model), energy_options(energy), section_options(section, false),
                boundary_options(boundary), trace_output_options(output)});
  if (!vm) return kExitSuccess;  // --help printed
  const TraceFormat format = output.format();
  const BoundaryMethod method = parse_method(boundary.method);
  reject_unused_options(method, *vm);
  validate_boundary_arguments(boundary, *vm);

  const TransitionSetup setup = setup_transition(model, energy, section);
  return write_boundary(context, setup, method, boundary, format, output.style());
}

}  // namespace escape::cli
