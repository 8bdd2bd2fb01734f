#include "escape/manifolds/threshold_speed.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/root_finding.hpp"
#include "escape/manifolds/format_vector.hpp"
#include "parallel_for.hpp"

namespace escape {

std::string to_string(ThresholdStop stop) {
  switch (stop) {
    case ThresholdStop::kConverged:
      return "converged";
    case ThresholdStop::kEscapesAtRest:
      return "escapes at rest";
    case ThresholdStop::kNoEscapeUpToBound:
      return "no escape up to the bound";
    case ThresholdStop::kUndecided:
      return "undecided";
    case ThresholdStop::kRootFailed:
      return "root failed";
  }
  return "unknown";
}

namespace {

double scan_points(double relative_step, double bound_factor, bool from_rest) {
  return 1.0 + (from_rest ? std::ceil(1.0 / relative_step) : 0.0) +
         std::ceil(std::log(bound_factor) / std::log1p(relative_step));
}

// Empty, or why the scan has too many speeds.
std::string scan_too_long(const ThresholdOptions& options, bool from_rest) {
  const double points = options.max_scan_points(from_rest);
  if (points <= ThresholdOptions::kMaxScanPointsLimit) return "";
  return "relative_step " + format_number(options.relative_step) + " with bound_factor " +
         format_number(options.bound_factor) + " makes up to " + format_number(points) +
         " scan speeds along a direction" + (from_rest ? " from rest" : "") + ", more than " +
         format_number(ThresholdOptions::kMaxScanPointsLimit) +
         "; relative_step must be at least " +
         format_number(smallest_relative_step(options.bound_factor, from_rest));
}

}  // namespace

bool ThresholdOptions::IsValid(std::string* error, bool from_rest) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(relative_step > 0.0) || !std::isfinite(relative_step)) {
    return fail("relative_step must be a finite number > 0, got " + format_number(relative_step));
  }
  if (!(bound_factor > 1.0) || !std::isfinite(bound_factor)) {
    return fail("bound_factor must be a finite number > 1, got " + format_number(bound_factor));
  }
  if (std::string why = scan_too_long(*this, from_rest); !why.empty()) return fail(why);
  if (!(tolerance > 0.0) || !(tolerance < relative_step)) {
    return fail("tolerance must be > 0 and below relative_step, got " + format_number(tolerance));
  }
  if (tolerance < RootOptions::kMinRelativeTolerance) {
    return fail("tolerance " + format_number(tolerance) +
                " cannot be met in double precision: it must be at least " +
                format_number(RootOptions::kMinRelativeTolerance) + " (4 eps)");
  }
  if (max_root_iterations < 1 || max_root_iterations > RootOptions::kMaxIterationsLimit) {
    return fail("max_root_iterations must lie in [1, " +
                format_number(RootOptions::kMaxIterationsLimit) + "], got " +
                format_number(max_root_iterations));
  }
  return true;
}

double ThresholdOptions::max_scan_points(bool from_rest) const {
  return scan_points(relative_step, bound_factor, from_rest);
}

double smallest_relative_step(double bound_factor, bool from_rest) {
  if (!(bound_factor > 1.0) || !std::isfinite(bound_factor)) {
    throw std::invalid_argument(
        "smallest_relative_step: bound_factor must be a finite number > 1, got " +
        format_number(bound_factor));
  }
  const auto too_many = [&](double step) {
    return scan_points(step, bound_factor, from_rest) > ThresholdOptions::kMaxScanPointsLimit;
  };
  // The count falls as the step grows (to 2, or 3 from rest): bisect in log(step).
  double fine = 1e-300;
  double coarse = 1e300;
  for (int i = 0; i < 200 && coarse > fine * (1.0 + 1e-12); ++i) {
    const double middle = std::sqrt(fine * coarse);
    (too_many(middle) ? fine : coarse) = middle;
  }
  return coarse;
}

namespace {

// An undecided orbit inside the root finder: no value may stand for it.
struct Undecided {
  double speed;
  EscapeResult result;
};

std::string undecided_message(double speed, const EscapeResult& r) {
  return "undecided orbit at speed " + format_number(speed) + ": " + to_string(r.reason) + " (" +
         r.message + ")";
}

}  // namespace

ThresholdSpeed threshold_speed(const KickProblem& problem, const Eigen::VectorXd& direction,
                               const ThresholdOptions& options) {
  std::string error;
  if (!options.IsValid(&error, problem.rest_energy() >= 0.0)) {
    throw std::invalid_argument("threshold_speed: " + error);
  }
  if (direction.size() != problem.degrees_of_freedom() || !direction.allFinite() ||
      !(direction.norm() > 0.0)) {
    throw std::invalid_argument("threshold_speed: the direction " + format_vector(direction) +
                                " is not a finite non-zero vector of " +
                                format_number(problem.degrees_of_freedom()) + " entries");
  }
  ThresholdSpeed out;
  out.direction = direction.normalized();
  out.scan_step = options.relative_step;
  out.energetic_bound = problem.energetic_bound(out.direction);
  out.reference_speed = out.energetic_bound > 0.0 ? out.energetic_bound : problem.speed_scale();
  out.bound = options.bound_factor * out.reference_speed;

  const EscapeClassifier& classifier = problem.classifier();
  std::map<double, EscapeResult> evaluated;
  auto evaluate = [&](double v) -> const EscapeResult& {
    const auto found = evaluated.find(v);
    if (found != evaluated.end()) return found->second;
    ++out.integrations;
    return evaluated.emplace(v, problem.classify(v * out.direction)).first->second;
  };

  // The scan.
  double previous = out.energetic_bound;
  double f_previous = 0.0;
  double v = out.energetic_bound;
  for (;;) {
    const EscapeResult& r = evaluate(v);
    ++out.scan_points;
    if (!r.decided()) {
      out.stop = ThresholdStop::kUndecided;
      out.message = undecided_message(v, r);
      out.escape = r;
      return out;
    }
    if (r.escaped()) break;
    if (v >= out.bound) {
      out.stop = ThresholdStop::kNoEscapeUpToBound;
      out.speed = out.bound;
      out.message = "no escape up to the speed " + format_number(out.bound) + " (" +
                    format_number(options.bound_factor) + " x " +
                    format_number(out.reference_speed) + ") along " + format_vector(out.direction) +
                    ", scanned in relative steps of " + format_number(options.relative_step);
      return out;
    }
    previous = v;
    f_previous = classifier.indicator(r);
    v = std::min(out.bound, v + options.relative_step * std::max(v, out.reference_speed));
  }
  if (v == out.energetic_bound) {
    // Only at v_E = 0: q0 at rest escapes.
    out.stop = ThresholdStop::kEscapesAtRest;
    out.speed = out.lower = 0.0;
    out.escape = evaluate(v);
    return out;
  }

  // The root between the last non-escaping and the first escaping speed.
  RootOptions root_options;
  root_options.relative_tolerance = options.tolerance;
  root_options.max_iterations = options.max_root_iterations;
  const auto indicator = [&](double speed) {
    const EscapeResult& r = evaluate(speed);
    if (!r.decided()) throw Undecided{speed, r};
    return classifier.indicator(r);
  };
  RootSummary root;
  try {
    root = find_root(indicator, previous, v, f_previous, classifier.indicator(evaluate(v)),
                     root_options);
  } catch (const Undecided& u) {
    out.stop = ThresholdStop::kUndecided;
    out.message = undecided_message(u.speed, u.result);
    out.escape = u.result;
    return out;
  }
  out.root_iterations = root.iterations;
  // The escaping end (the upper one, unless the bracket narrowed onto a second threshold).
  const bool upper_escapes = root.bracket.f_upper > 0.0;
  out.speed = upper_escapes ? root.bracket.upper : root.bracket.lower;
  out.lower = upper_escapes ? root.bracket.lower : root.bracket.upper;
  if (!root.converged()) {
    out.stop = ThresholdStop::kRootFailed;
    out.message = "find_root: " + to_string(root.stop) + " after " +
                  format_number(root.iterations) + " evaluations (max_root_iterations " +
                  format_number(options.max_root_iterations) + ") in [" + format_number(previous) +
                  ", " + format_number(v) + "]: the bracket [" + format_number(root.bracket.lower) +
                  ", " + format_number(root.bracket.upper) +
                  "] is still wider than the tolerance " + format_number(options.tolerance) +
                  " relative to the speed";
    return out;
  }
  out.stop = ThresholdStop::kConverged;
  out.escape = evaluate(out.speed);
  return out;
}

std::vector<ThresholdSpeed> threshold_speeds(const KickProblem& problem,
                                             const std::vector<Eigen::VectorXd>& directions,
                                             const ThresholdOptions& options, int threads) {
  std::vector<ThresholdSpeed> out(directions.size());
  detail::parallel_for(static_cast<int>(directions.size()), threads, [&](int k) {
    const auto i = static_cast<std::size_t>(k);
    out[i] = threshold_speed(problem, directions[i], options);
  });
  return out;
}

std::vector<Eigen::VectorXd> circle_directions(int count) {
  if (count < 1) {
    throw std::invalid_argument("circle_directions: count must be >= 1, got " +
                                format_number(count));
  }
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double a = 2.0 * std::numbers::pi * k / count;
    out.push_back(Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return out;
}

const ThresholdSpeed& ThresholdScan::best() const {
  if (minimum < 0) throw std::logic_error("ThresholdScan::best: no direction converged");
  return speeds[static_cast<std::size_t>(minimum)];
}

ThresholdScan scan_threshold_speeds(const KickProblem& problem,
                                    const std::vector<Eigen::VectorXd>& directions,
                                    const ThresholdOptions& options, int threads) {
  ThresholdScan scan;
  scan.speeds = threshold_speeds(problem, directions, options, threads);
  for (std::size_t k = 0; k < scan.speeds.size(); ++k) {
    const ThresholdSpeed& t = scan.speeds[k];
    if (t.converged()) {
      ++scan.converged;
      if (scan.minimum < 0 || t.speed < scan.best().speed) scan.minimum = static_cast<int>(k);
    } else if (t.stop == ThresholdStop::kNoEscapeUpToBound) {
      ++scan.no_escape;
    } else {
      ++scan.failed;
    }
  }
  return scan;
}

}  // namespace escape
