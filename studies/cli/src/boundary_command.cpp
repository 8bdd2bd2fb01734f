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

#include "escape/cli/boundary_json.hpp"
#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/progress_reporter.hpp"
#include "escape/cli/transition.hpp"
#include "escape/core/format.hpp"
#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/section.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/boundary_limits.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/energy_section.hpp"
#include "escape/manifolds/linear_comparison.hpp"
#include "escape/manifolds/linear_error.hpp"
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/nonlinear_transition_ellipsoid.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/stable_manifold_shooting.hpp"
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
  bool quiet = false;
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
  add("quiet", po::bool_switch(&arguments.quiet),
      "no progress on standard error (by default: a live line on a terminal, else a one-line "
      "summary of the rays when they are done)");
  add("rays", po::value(&arguments.rays)->value_name("N"),
      "number of rays (bisection, manifold), meridians (ellipsoid) or trace points (linear), "
      "3 <= N <= 1000000; for models of N != 2 degrees of freedom the number of directions of the "
      "rays "
      "on the sphere S^(2N-3) (bisection, manifold), of the meridians through them (ellipsoid) or "
      "of trace points (linear) (default: 128)");
  add("points", po::value<int>()->value_name("N"), "the same as --rays");
  add("tol", po::value(&arguments.tolerance)->value_name("TOL"),
      "bisection: tolerance along each ray, relative to the linear trace's size (the distance "
      "from the centre to the trace along the ray); manifold: Newton tolerance on the energy "
      "(relative to h) and on the ray angle; 1e-14 <= TOL < 1e-2 (default: 1e-10)");
  add("threads", po::value(&arguments.threads)->value_name("N"),
      "threads for the rays, N >= 1 (default: all hardware threads; the manifold method's "
      "start and trace are sequential, its rays parallel)");
  add("neck-width", po::value<double>()->value_name("W"),
      "half width w of the neck |xi| < w, in units of the neck position coordinate xi; it must "
      "contain the section (default: 5 x the largest |xi| on the linear trace, but not past "
      "half the way to the nearest well or singularity along the reaction line)");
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
  const std::string rays_name = vm.count("points") != 0 ? "--points" : "--rays";
  if (const std::string error = boundary_points_error(arguments.rays, 3, rays_name);
      !error.empty()) {
    throw std::invalid_argument(error);
  }
  if (const std::string error = boundary_tolerance_error(arguments.tolerance, "--tol");
      !error.empty()) {
    throw std::invalid_argument(error);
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

// A boundary with failed rays is incomplete: its points are printed, then this reports the
// failure and the command exits 1 (as `escape lyapunov` does for a family that stops short).
int report_incomplete(const CommandContext& context, const TransitBoundary& b, TraceFormat format) {
  const int failed = b.method == BoundaryMethod::kLinear ? 0 : b.summary.rays_failed;
  if (failed == 0) return kExitSuccess;
  context.err << "escape: error: INCOMPLETE boundary: " << failed << " of " << b.summary.rays
              << " rays failed";
  if (b.bisection) {
    context.err << " (" << b.summary.undecided
                << " undecided orbits: raise --time-limit, or narrow "
                << "--neck-width if the orbits wander into another well)";
  }
  context.err << "; the points found are printed"
              << (format == TraceFormat::kJson ? ", the failed rays listed in failed_rays" : "")
              << "\n";
  return kExitFailure;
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

// The section is on both sides of the neck: a transit either way counts (2 and N DOF).
void warn_if_section_crosses_neck(const CommandContext& context, const NeckReach& xi) {
  if (xi.crosses()) {
    context.err << "escape: warning: the section crosses the saddle's dividing surface xi = 0 "
                   "(xi from "
                << format_number(xi.min) << " to " << format_number(xi.max)
                << " on the linear trace): its orbits start on both sides of the neck and a "
                   "transit either way counts\n";
  }
}

// One boundary of the problem by `method`, with the command's options (boundary_method.hpp
// picks the kernel the problem has); `linear` is the problem's reference_trace.
TransitBoundary compute(const CommandContext& context, const TransitProblem& problem,
                        const ReferenceTrace& linear, BoundaryMethod method,
                        const BoundaryArguments& arguments) {
  BoundaryMethodOptions options;
  options.rays = arguments.rays;
  if (method == BoundaryMethod::kLinear) return compute_boundary(problem, method, options);
  if (linear.empty) {
    throw std::invalid_argument(
        to_string(method) + " needs a transit start point, but the linear trace is empty (" +
        linear.reason + "); `escape boundary --method linear` reports the empty trace as a result");
  }
  if (linear.toward_saddle_fraction < 1.0) {
    context.err << "escape: warning: the section is not transverse on the whole linear trace ("
                << format_number(linear.toward_saddle_fraction)
                << " of its points move towards the saddle): where the branch towards the saddle "
                   "ends, the boundary follows its edge, not the trace\n";
  }
  options.tolerance = arguments.tolerance;
  options.threads = arguments.threads;
  options.time_limit = arguments.time_limit.value_or(0.0);  // 0: the method's default
  if (method == BoundaryMethod::kBisection) {
    warn_if_section_crosses_neck(context, problem.neck_reach());
    options.neck_half_width = bisection_options(problem, method, arguments).neck.half_width;
  }
  if (method == BoundaryMethod::kManifold) {
    if (arguments.start_surface == "flights") {
      options.start_surface = StartSurface::kQuadraticGraph;
    } else if (arguments.start_surface == "parameterization") {
      options.start_surface = StartSurface::kParameterization;
    } else {
      throw UsageError("--start-surface must be 'flights' or 'parameterization', got '" +
                       arguments.start_surface + "'");
    }
  }
  ProgressReporter progress(context.err, progress_mode(context, arguments.quiet), "boundary rays");
  options.progress = progress.callback();
  TransitBoundary b = compute_boundary(problem, method, options);
  progress.finish();
  return b;
}

// One extremum of the worst case: its boundary point as the boundary's points print it
// ({direction, radius, point, state}), the distances, and how its search went; in 2 DOF with
// the angle and the bracket of the rays, in N DOF with the neighbourhood of the search.
Json json_extremum(const LinearErrorExtremum& e, int dimension) {
  const bool circle = dimension == 2;
  Json out = Json{{"found", e.found}};
  if (e.found) {
    const Json point = json_boundary_point(e.point);
    out["direction"] = point["direction"];
    if (circle) out["angle"] = e.point.angle;
    out["radius"] = point["radius"];
    out["distance"] = e.distance;
    out["signed"] = e.signed_distance;
    out["section_distance"] = e.section_distance;
    out["point"] = point["point"];
    out["state"] = point["state"];
  } else {
    for (const char* key : {"direction", "angle", "radius", "distance", "signed",
                            "section_distance", "point", "state"}) {
      if (circle || std::string(key) != "angle") out[key] = nullptr;
    }
  }
  out["sampled_distance"] = e.sampled_distance;
  if (circle) {
    out["bracket"] = Json::array({e.lower, e.upper});
  } else {
    out["sampled_direction"] = json_matrix(e.sampled_direction);
    out["neighbourhood"] = e.neighbourhood;
  }
  out["candidates"] = e.candidates;
  out["evaluations"] = e.evaluations;
  out["stop"] = to_string(e.stop);
  if (!e.converged()) out["reason"] = e.message;
  return out;
}

Json json_worst_case(const LinearErrorSummary& s) {
  return Json{{"farthest", json_extremum(s.farthest, s.dimension)},
              {"nearest", json_extremum(s.nearest, s.dimension)},
              {"optimizer", Json{{"algorithm", s.algorithm},
                                 {"samples", s.samples},
                                 {"filled", s.filled},
                                 {"max_spacing", s.max_spacing},
                                 {"evaluations", s.evaluations},
                                 {"integrations", s.integrations},
                                 {"angle_tolerance", s.angle_tolerance},
                                 {"radius_tolerance", s.radius_tolerance},
                                 {"converged", s.converged()},
                                 {"stop", to_string(s.stop())},
                                 {"wall_time", s.wall_seconds},
                                 {"threads", s.threads}}}};
}

// The worst case of the linear picture from the boundary's rays, each ray solved by
// bisection (the nonlinear truth, whichever method made the boundary), in 2 or N DOF;
// nothing, with a warning, where the bisection cannot start (its start point, the trace's
// centre, does not transit).
std::optional<LinearErrorSummary> locate_worst_case(const CommandContext& context,
                                                    const TransitProblem& problem,
                                                    const BisectionOptions& bisection,
                                                    const TransitBoundary& b) {
  LinearErrorOptions options;
  options.bisection = bisection;
  options.bisection.progress = nullptr;
  try {
    return locate_linear_error(problem, b, options);
  } catch (const std::invalid_argument& e) {
    context.err << "escape: warning: the worst case of the linear picture was not located: "
                << e.what() << "\n";
    return std::nullopt;
  }
}

// What the directions of the boundary's points are, for its JSON.
const char* directions_construction(BoundaryMethod method, DirectionFrame frame) {
  if (frame == DirectionFrame::kSymmetric) {
    return method == BoundaryMethod::kLinear
               ? "the trace at equally spaced parameter angles from its major axis; each point's "
                 "direction and radius are where it lies"
           : method == BoundaryMethod::kEllipsoid
               ? "the nonlinear ellipsoid's meridians, printed by the angle of their points; each "
                 "point's direction and radius are where it lies"
               : "rays at the angles 2 pi k / count, directions u = (cos, sin); x = center + r "
                 "shape^(-1/2) u, r = 1 on the linear trace";
  }
  return method == BoundaryMethod::kEllipsoid
             ? "sphere_directions: Halton points through the inverse normal distribution, "
               "normalized; one meridian of the linear ellipsoid through each, its point placed "
               "on the ray of its own direction, r = 1 on the linear trace"
             : "sphere_directions: Halton points through the inverse normal distribution, "
               "normalized; rays x = center + r axes diag(semi_axes) u, r = 1 on the linear trace";
}

// One boundary of any method on a problem of any N, as CSV (the found points, the ellipsoid's
// by the angle of their points) or JSON with the keys of every dimension (docs/cli.md); the
// polygon comparison of a curve is null where the section has more than 2 free coordinates.
int write_boundary(const CommandContext& context, const TransitionSetup& setup,
                   BoundaryMethod method, const BoundaryArguments& arguments, TraceFormat format,
                   JsonStyle style) {
  const TransitProblem& problem = setup.problem;
  const ReferenceTrace linear_trace = reference_trace(problem);
  const TransitBoundary b = compute(context, problem, linear_trace, method, arguments);
  const bool linear = method == BoundaryMethod::kLinear;
  const auto finish = [&] { return report_incomplete(context, b, format); };
  // The ellipsoid's meridians are not rays: its points are printed by their angle.
  std::vector<const BoundaryPoint*> printed;
  if (method == BoundaryMethod::kEllipsoid) {
    printed = b.ordered_points();
  } else {
    for (const BoundaryPoint& p : b.points) {
      if (p.ok) printed.push_back(&p);
    }
  }
  if (format == TraceFormat::kCsv) {
    if (linear && b.stop == BoundaryStop::kEmpty) {
      context.err << "escape: note: empty trace: " << b.message << "\n";
    }
    std::vector<Eigen::VectorXd> points;
    for (const BoundaryPoint* p : printed) points.push_back(p->point);
    require_finite_points(points, problem.energy());
    write_points_csv(context.out, setup.free_names, points);
    return finish();
  }
  Json out = Json{{"method", to_string(method)}};
  const Json header = transition_header_json(setup);
  for (auto it = header.begin(); it != header.end(); ++it) {
    if (it.key() == "kind") out["degrees_of_freedom"] = problem.degrees_of_freedom();
    out[it.key()] = it.value();
  }
  out["directions"] =
      Json{{"count", arguments.rays},
           {"sphere_dimension", setup.free_names.size() - 1},
           {"construction", directions_construction(method, direction_frame(problem))}};
  add_boundary_points(b, &out);
  out["linear_trace"] = json_linear_trace(linear_trace);
  out["comparison"] = nullptr;
  out["worst_case"] = nullptr;
  if (!linear) {
    std::optional<LinearErrorSummary> worst;
    if (!arguments.no_worst_case) {
      worst = locate_worst_case(context, problem, bisection_options(problem, method, arguments), b);
    }
    // The keys of every dimension, then a curve's polygons and the worst case's.
    Json comparison = comparison_to_json(compare_with_linear(b));
    Json polygons = nullptr;
    if (b.reference.dimension() == 2) {  // a curve: its polygon against the trace's
      Curve curve;
      for (const BoundaryPoint* p : printed) curve.emplace_back(p->point[0], p->point[1]);
      polygons = json_comparison_with_linear(curve, b.reference_ellipse());
    }
    for (const char* key : {"relative_hausdorff", "relative_area_linear", "relative_area_boundary",
                            "relative_area_overlap"}) {
      comparison[key] = polygons.is_object() ? polygons[key] : Json(nullptr);
    }
    const bool located = worst && worst->farthest.found;
    // The largest |r - 1| read off the points, and located between them.
    comparison["max_distance_rays"] = max_radial_distance(b.radii());
    comparison["max_distance_linear"] = located ? Json(worst->farthest.distance) : Json(nullptr);
    out["comparison"] = std::move(comparison);
    out["worst_case"] = worst ? json_worst_case(*worst) : Json(nullptr);
  }
  require_finite_output(out, problem.energy());
  write_json(context.out, out, style);
  return finish();
}

// What a method needs beyond a transit problem: the start surface of the parameterization
// is the planar problem's.
void require_method_inputs(BoundaryMethod method, const TransitionSetup& setup,
                           const BoundaryArguments& arguments) {
  if (method == BoundaryMethod::kManifold && arguments.start_surface != "flights" &&
      !setup.problem.has_planar_form()) {
    throw std::invalid_argument("--start-surface " + arguments.start_surface +
                                " is implemented for 2 degrees of freedom only; model '" +
                                setup.model.entry->name + "' has " +
                                format_number(setup.problem.degrees_of_freedom()) +
                                " (the N-DOF manifold method flies from the refined start "
                                "surface: --start-surface flights)");
  }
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
  require_method_inputs(method, setup, boundary);
  warn_about_singularities(context.err, setup.model, section.section, setup.problem);
  return write_boundary(context, setup, method, boundary, format, output.style());
}

}  // namespace escape::cli
