// escape boundary: the boundary of transit orbits on a section at energy h: the nonlinear
// one by bisection along rays (manifolds/bisection_boundary.hpp) or as the stable manifold
// of the saddle cut by the energy and the section (manifolds/stable_manifold_boundary.hpp),
// or the linear trace; as JSON (default) or the boundary points as CSV.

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
#include "escape/manifolds/neck_classifier.hpp"
#include "escape/manifolds/stable_manifold_boundary.hpp"

namespace escape::cli {
namespace {

enum class BoundaryMethod { kBisection, kManifold, kLinear };

constexpr const char* kMethodNames = "bisection, manifold, linear";

// Default neck half width, in multiples of the largest |xi| on the linear trace.
constexpr double kNeckWidthFactor = 5.0;

// Samples of the linear trace used to measure how far the section reaches along the neck.
constexpr int kNeckSamples = 360;

BoundaryMethod parse_method(const std::string& text) {
  if (text == "bisection") return BoundaryMethod::kBisection;
  if (text == "manifold") return BoundaryMethod::kManifold;
  if (text == "linear") return BoundaryMethod::kLinear;
  std::string message("--method must be one of: ");
  message += kMethodNames;
  message += text.empty() ? std::string(" (required)") : "; got '" + text + "'";
  throw UsageError(message);
}

std::string to_string(BoundaryMethod method) {
  switch (method) {
    case BoundaryMethod::kBisection:
      return "bisection";
    case BoundaryMethod::kManifold:
      return "manifold";
    case BoundaryMethod::kLinear:
      return "linear";
  }
  return "?";
}

struct BoundaryArguments {
  std::string method;
  int rays = 128;
  std::optional<int> points;  // --points, the same as --rays
  double tolerance = 1e-10;
  int threads = 0;  // 0: all hardware threads
  std::optional<double> neck_width;
  std::optional<double> time_limit;
};

po::options_description boundary_options(BoundaryArguments& arguments) {
  po::options_description options("Boundary options");
  auto add = options.add_options();
  add("method", po::value(&arguments.method)->value_name("M"),
      "'bisection' (the nonlinear boundary: bisection along rays on the full flow), 'manifold' "
      "(the nonlinear boundary as the saddle's stable manifold cut by the energy and the "
      "section: shooting and pseudo-arclength continuation; damped saddles only) or 'linear' "
      "(the linear trace, as `escape transition` gives it) (required)");
  add("rays", po::value(&arguments.rays)->value_name("N"),
      "number of rays (bisection, manifold) or of trace points (linear), N >= 3 (default: 128)");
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
      "manifold: limit of each backward flight to the section; T > 0 (default: 60 / lambda; "
      "manifold: 4 tau + 20 / beta2)");
  return options;
}

// An option given for a method that does not use it is an error, not ignored.
void reject_unused_options(BoundaryMethod method, const po::variables_map& vm) {
  struct Unused {
    const char* option;
    bool applies;
    const char* why;
  };
  const bool linear = method == BoundaryMethod::kLinear;
  const Unused options[] = {
      {"tol", !linear, "the linear trace is closed-form: nothing is iterated"},
      {"threads", !linear, "the linear trace is closed-form: no rays are solved"},
      {"time-limit", !linear, "the linear trace integrates no orbits"},
      {"neck-width", method == BoundaryMethod::kBisection,
       linear ? "the linear trace classifies no orbits"
              : "the manifold method classifies no orbits"},
  };
  for (const Unused& option : options) {
    if (!option.applies && vm.count(option.option) != 0) {
      const std::string name = option.option;
      throw std::invalid_argument("--" + name +
                                  (name == "neck-width" ? " applies to --method bisection only ("
                                                        : " does not apply to --method linear (") +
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
Json json_linear_trace(const SectionTrace& trace) {
  Json out = Json{{"empty", trace.empty}};
  if (trace.empty) {
    out["reason"] = trace.reason;
    for (const char* key : {"center", "semi_axes", "angle", "area"}) out[key] = nullptr;
    return out;
  }
  out.update(json_ellipse(trace.ellipse));
  return out;
}

// The range of the neck coordinate xi over the part of the section the bisection starts
// from: the linear trace and its centre.
struct NeckReach {
  double min = 0.0;
  double max = 0.0;

  double extent() const { return std::max(std::abs(min), std::abs(max)); }
};

NeckReach section_neck_reach(const TransitionSetup& setup, const EnergySection& section,
                             const NeckClassifier& probe) {
  const SectionTrace dense = setup.boundary->trace(setup.section, kNeckSamples);
  std::vector<double> xi;
  for (const State& dz : dense.states) {
    xi.push_back(probe.neck_coordinate(setup.saddle.state() + dz));
  }
  const Eigen::Vector2d c = dense.ellipse.center;
  if (const std::optional<State> z = section.state(c[0], c[1])) {
    xi.push_back(probe.neck_coordinate(*z));
  }
  const auto [lo, hi] = std::minmax_element(xi.begin(), xi.end());
  return NeckReach{*lo, *hi};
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

// A nonlinear method needs the linear trace (its start and reference).
SectionTrace nonempty_trace(const TransitionSetup& setup, const BoundaryArguments& arguments,
                            BoundaryMethod method) {
  SectionTrace trace = setup.boundary->trace(setup.section, arguments.rays);
  if (trace.empty) {
    std::string message(to_string(method));
    message += " needs a transit start point, but the linear trace is empty (";
    message += trace.reason;
    message += "); `escape boundary --method linear` reports the empty trace as a result";
    throw std::invalid_argument(message);
  }
  return trace;
}

int write_linear(const CommandContext& context, const TransitionSetup& setup,
                 const BoundaryArguments& arguments, TraceFormat format, JsonStyle style) {
  const auto start = std::chrono::steady_clock::now();
  const SectionTrace trace = setup.boundary->trace(setup.section, arguments.rays);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (format == TraceFormat::kCsv) {
    if (trace.empty) context.err << "escape: note: empty trace: " << trace.reason << "\n";
    require_finite_output(json_points(trace.points), setup.energy);
    write_points_csv(context.out, setup.section, trace.points);
    return kExitSuccess;
  }
  Json out = Json{{"method", to_string(BoundaryMethod::kLinear)}};
  out.update(transition_header_json(setup));
  out["points"] = json_points(trace.points);
  const int count = trace.empty ? 0 : static_cast<int>(trace.points.size());
  out["summary"] = Json{
      {"rays", arguments.rays}, {"rays_ok", count},  {"rays_failed", 0}, {"integrations", 0},
      {"undecided", 0},         {"wall_time", wall}, {"threads", 1},     {"tolerance", nullptr},
  };
  out["failed_rays"] = Json::array();
  out["linear_trace"] = json_linear_trace(trace);
  require_finite_output(out, setup.energy);
  write_json(context.out, out, style);
  return kExitSuccess;
}

int write_bisection(const CommandContext& context, const TransitionSetup& setup,
                    const BoundaryArguments& arguments, TraceFormat format, JsonStyle style) {
  const SectionTrace trace = nonempty_trace(setup, arguments, BoundaryMethod::kBisection);
  const DynamicalSystem& system = *setup.model.system;
  const EnergySection section(system, setup.saddle, setup.section, setup.energy, setup.energy_mode);

  // The neck must contain the section: measure how far the section reaches along xi.
  NeckOptions neck_options;
  neck_options.half_width = 1.0;  // only to read the neck coordinate
  const NeckReach xi =
      section_neck_reach(setup, section, NeckClassifier(system, setup.saddle, neck_options));
  const double reach = xi.extent();
  if (xi.min < 0.0 && xi.max > 0.0) {
    context.err << "escape: warning: the section crosses the saddle's dividing surface xi = 0 "
                   "(xi from "
                << format_number(xi.min) << " to " << format_number(xi.max)
                << " on the linear trace): its orbits start on both sides of the neck and a "
                   "transit either way counts\n";
  }
  if (arguments.neck_width) {
    if (!(*arguments.neck_width > reach)) {
      throw std::invalid_argument(
          "--neck-width " + format_number(*arguments.neck_width) +
          " does not contain the section: the neck coordinate reaches |xi| = " +
          format_number(reach) + " on the linear trace (the default half width is " +
          format_number(kNeckWidthFactor * reach) + ")");
    }
    neck_options.half_width = *arguments.neck_width;
  } else {
    if (!(reach > 0.0)) {
      throw std::invalid_argument(
          "the section lies on the saddle's dividing surface xi = 0; give --neck-width");
    }
    neck_options.half_width = kNeckWidthFactor * reach;
  }
  neck_options.time_limit = arguments.time_limit.value_or(0.0);  // 0: the library's default
  const NeckClassifier neck(system, setup.saddle, neck_options);

  BisectionOptions options;
  options.rays = arguments.rays;
  options.tolerance = arguments.tolerance;
  options.threads = arguments.threads;
  const BisectionBoundary boundary = bisection_boundary(section, neck, trace.ellipse, options);
  const BisectionSummary& summary = boundary.summary;
  const Curve points = boundary.points();
  if (points.size() < 3) {
    std::string message("bisection found only ");
    message += format_number(points.size());
    message += " of ";
    message += format_number(summary.rays);
    message += " boundary points";
    for (const BisectionRay& ray : boundary.rays) {
      if (!ray.ok) {
        message += "; first failure (ray at angle " + format_number(ray.angle) + "): ";
        message += ray.failure;
        break;
      }
    }
    throw std::runtime_error(message);
  }
  if (summary.rays_failed > 0) {
    context.err << "escape: warning: " << summary.rays_failed << " of " << summary.rays
                << " rays failed (" << summary.undecided
                << " undecided orbits); their points are left out"
                << (format == TraceFormat::kJson ? " (see failed_rays)" : "") << "\n";
  }
  if (format == TraceFormat::kCsv) {
    require_finite_output(json_points(points), setup.energy);
    write_points_csv(context.out, setup.section, points);
    return kExitSuccess;
  }

  Json out = Json{{"method", to_string(BoundaryMethod::kBisection)}};
  out.update(transition_header_json(setup));
  out["neck"] = Json{{"half_width", neck.half_width()}, {"time_limit", neck.time_limit()}};
  out["points"] = json_points(points);
  out["summary"] = Json{
      {"rays", summary.rays},
      {"rays_ok", summary.rays_ok},
      {"rays_failed", summary.rays_failed},
      {"integrations", summary.integrations},
      {"undecided", summary.undecided},
      {"wall_time", summary.wall_seconds},
      {"threads", summary.threads},
      {"tolerance", summary.tolerance},
  };
  Json failed = Json::array();
  for (const BisectionRay& ray : boundary.rays) {
    if (!ray.ok) failed.push_back(Json{{"angle", ray.angle}, {"reason", ray.failure}});
  }
  out["failed_rays"] = std::move(failed);
  out["linear_trace"] = json_linear_trace(trace);
  out["comparison"] = json_comparison_with_linear(points, trace.ellipse);
  require_finite_output(out, setup.energy);
  write_json(context.out, out, style);
  return kExitSuccess;
}

int write_manifold(const CommandContext& context, const TransitionSetup& setup,
                   const BoundaryArguments& arguments, TraceFormat format, JsonStyle style) {
  const SectionTrace trace = nonempty_trace(setup, arguments, BoundaryMethod::kManifold);
  const DynamicalSystem& system = *setup.model.system;
  const EnergySection section(system, setup.saddle, setup.section, setup.energy, setup.energy_mode);
  ManifoldBoundaryOptions options;
  options.points = arguments.rays;
  options.tolerance = arguments.tolerance;
  options.time_limit = arguments.time_limit.value_or(0.0);  // 0: the library's default
  options.threads = arguments.threads;
  const ManifoldBoundary boundary =
      stable_manifold_boundary(system, setup.saddle, section, trace.ellipse, options);
  const ManifoldBoundarySummary& summary = boundary.summary;
  const Curve points = boundary.curve();
  const int failed = summary.points - summary.points_ok;
  if (points.size() < 3) {
    std::string message("the stable-manifold continuation found only ");
    message += format_number(points.size());
    message += " of ";
    message += format_number(summary.points);
    message += " boundary points (" + summary.trace_stop + ")";
    for (const ManifoldBoundaryPoint& point : boundary.points) {
      if (!point.ok) {
        message += "; first failure (ray at angle " + format_number(point.angle) + "): ";
        message += point.failure;
        break;
      }
    }
    throw std::runtime_error(message);
  }
  if (failed > 0) {
    context.err << "escape: warning: " << failed << " of " << summary.points
                << " rays failed; their points are left out"
                << (format == TraceFormat::kJson ? " (see failed_rays)" : "") << "\n";
  }
  if (format == TraceFormat::kCsv) {
    require_finite_output(json_points(points), setup.energy);
    write_points_csv(context.out, setup.section, points);
    return kExitSuccess;
  }

  Json out = Json{{"method", to_string(BoundaryMethod::kManifold)}};
  out.update(transition_header_json(setup));
  out["points"] = json_points(points);
  out["summary"] = Json{
      {"rays", summary.points},
      {"rays_ok", summary.points_ok},
      {"rays_failed", failed},
      {"integrations", summary.integrations},
      {"undecided", 0},
      {"wall_time", summary.wall_seconds},
      {"threads", summary.threads},
      {"tolerance", summary.tolerance},
      {"newton_iterations", summary.newton_iterations},
      {"closed", summary.closed},
      {"forward_time", summary.forward_time},
      {"start", Json{{"azimuth", summary.start_azimuth},
                     {"scale", summary.start_scale},
                     {"linear_azimuth", summary.linear_azimuth},
                     {"shots", summary.start_iterations},
                     {"azimuths_tried", summary.start_attempts}}},
      {"trace", Json{{"steps", summary.trace_steps},
                     {"rejected", summary.trace_rejected},
                     {"stop", summary.trace_stop}}},
      {"refinement", Json{{"refined", summary.refined},
                          {"forward_flights", summary.refinement_integrations},
                          {"max_correction", summary.max_refinement}}},
  };
  Json failed_rays = Json::array();
  for (const ManifoldBoundaryPoint& point : boundary.points) {
    if (!point.ok) failed_rays.push_back(Json{{"angle", point.angle}, {"reason", point.failure}});
  }
  out["failed_rays"] = std::move(failed_rays);
  out["linear_trace"] = json_linear_trace(trace);
  out["comparison"] = json_comparison_with_linear(points, trace.ellipse);
  require_finite_output(out, setup.energy);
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
  if (method == BoundaryMethod::kLinear) {
    return write_linear(context, setup, boundary, format, output.style());
  }
  if (method == BoundaryMethod::kManifold) {
    return write_manifold(context, setup, boundary, format, output.style());
  }
  return write_bisection(context, setup, boundary, format, output.style());
}

}  // namespace escape::cli
