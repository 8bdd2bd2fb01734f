#include "escape/manifolds/linear_error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <nlopt.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "parallel_for.hpp"

namespace escape {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

enum class Goal { kFarthest, kNearest };

// A found point of the samples, by its angle about the reference centre.
struct Sample {
  double angle = 0.0;  // in [0, 2 pi)
  double f = 0.0;      // r - 1
};

// One local search: the angles it may try, where it starts, and what it minimizes.
struct Bracket {
  Goal goal = Goal::kFarthest;
  double lower = 0.0;
  double start = 0.0;
  double upper = 0.0;
  bool crossing = false;  // nearest: r - 1 changes sign in the bracket
};

struct Search {
  Bracket bracket;
  bool found = false;
  BoundaryPoint best;
  double best_f = 0.0;  // r - 1 at best
  int evaluations = 0;
  long integrations = 0;
  ExtremumStop stop = ExtremumStop::kRayFailed;
  std::string message;
};

double wrap(double angle) {
  double a = std::fmod(angle, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a;
}

bool better(Goal goal, double f, double than) {
  return goal == Goal::kFarthest ? std::abs(f) > std::abs(than) : std::abs(f) < std::abs(than);
}

ExtremumStop stop_of(nlopt::result result) {
  switch (result) {
    case nlopt::XTOL_REACHED:
      return ExtremumStop::kAngleTolerance;
    case nlopt::STOPVAL_REACHED:
      return ExtremumStop::kOnTheTrace;
    case nlopt::SUCCESS:
    case nlopt::FTOL_REACHED:  // not set here
      return ExtremumStop::kConverged;
    case nlopt::MAXEVAL_REACHED:
      return ExtremumStop::kMaxEvaluations;
    case nlopt::ROUNDOFF_LIMITED:
      return ExtremumStop::kRoundoffLimited;
    default:
      return ExtremumStop::kOptimizerFailure;
  }
}

// The objective as NLopt calls it: a std::function behind the void pointer.
using Objective = std::function<double(double)>;
double call_objective(const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
  return (*static_cast<const Objective*>(data))(x[0]);
}

// Polishes one bracket with LN_BOBYQA (see the header for the objectives and stops).
Search polish(const BisectionRaySearch& rays, const Bracket& bracket,
              const LinearErrorOptions& options) {
  Search out;
  out.bracket = bracket;
  const double tolerance = options.bisection.tolerance;
  // One ray solve at `angle`: r - 1, or nothing where the ray failed.
  auto evaluate = [&](double angle) -> std::optional<double> {
    BisectionRayPoint ray = rays.solve(wrap(angle));
    ++out.evaluations;
    out.integrations += ray.point.integrations;
    if (!ray.point.ok) {
      out.message = "ray at angle " + format_number(wrap(angle)) + " failed: " + ray.point.failure;
      return std::nullopt;
    }
    const double f = ray.point.radius - 1.0;
    if (!out.found || better(bracket.goal, f, out.best_f)) {
      out.found = true;
      out.best = std::move(ray.point);
      out.best_f = f;
    }
    return f;
  };

  const double width = bracket.upper - bracket.lower;
  if (!(width > options.angle_tolerance)) {
    out.stop = evaluate(bracket.start) ? ExtremumStop::kBracketResolved : ExtremumStop::kRayFailed;
    if (out.stop == ExtremumStop::kBracketResolved) {
      out.message = "the bracket is narrower than the angle tolerance";
    }
    return out;
  }

  bool ray_failed = false;
  const Objective objective = [&](double angle) {
    const std::optional<double> f = evaluate(angle);
    if (!f) {
      ray_failed = true;
      throw nlopt::forced_stop();
    }
    if (bracket.goal == Goal::kNearest && bracket.crossing) return *f * *f;
    return std::abs(*f);
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, 1);
  opt.set_lower_bounds(bracket.lower);
  opt.set_upper_bounds(bracket.upper);
  opt.set_xtol_abs(options.angle_tolerance);
  opt.set_maxeval(options.max_evaluations);
  const double room = std::min(bracket.start - bracket.lower, bracket.upper - bracket.start);
  opt.set_initial_step(room > 0.0 ? 0.5 * room : 0.25 * width);
  void* data = const_cast<Objective*>(&objective);
  if (bracket.goal == Goal::kFarthest) {
    opt.set_max_objective(call_objective, data);
  } else {
    opt.set_min_objective(call_objective, data);
    if (bracket.crossing) opt.set_stopval(tolerance * tolerance);
  }
  std::vector<double> x = {std::clamp(bracket.start, bracket.lower, bracket.upper)};
  double value = 0.0;
  std::string thrown;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::forced_stop&) {       // a failed ray: its reason is in out.message
  } catch (const nlopt::roundoff_limited&) {  // reported as the stop
  } catch (const std::exception& e) {
    thrown = e.what();
  }
  // Anything else thrown (by NLopt or the objective) is a failure of the optimizer.
  out.stop = ray_failed       ? ExtremumStop::kRayFailed
             : thrown.empty() ? stop_of(opt.last_optimize_result())
                              : ExtremumStop::kOptimizerFailure;
  if (out.stop == ExtremumStop::kOptimizerFailure) {
    out.message =
        "NLopt: " +
        std::string(nlopt_result_to_string(static_cast<nlopt_result>(opt.last_optimize_result()))) +
        (thrown.empty() ? "" : " (" + thrown + ")");
  } else if (out.stop != ExtremumStop::kRayFailed) {
    out.message = to_string(out.stop);
  }
  return out;
}

// The local extrema of |r - 1| among the samples that may hide the global one (see the
// header), as brackets between their neighbour rays; the nearest point's bracket is a
// crossing of the trace where there is one.
std::vector<Bracket> candidates(const std::vector<Sample>& s, Goal goal, double margin,
                                int max_candidates) {
  const int n = static_cast<int>(s.size());
  auto prev = [&](int i) { return i > 0 ? s[i - 1].angle : s[n - 1].angle - kTwoPi; };
  auto next = [&](int i) { return i + 1 < n ? s[i + 1].angle : s[0].angle + kTwoPi; };
  auto f_prev = [&](int i) { return s[(i + n - 1) % n].f; };
  auto f_next = [&](int i) { return s[(i + 1) % n].f; };
  std::vector<Bracket> out;
  if (goal == Goal::kNearest) {
    int best = -1;
    for (int i = 0; i < n; ++i) {
      if (s[i].f * f_next(i) > 0.0) continue;
      const double closest = std::min(std::abs(s[i].f), std::abs(f_next(i)));
      if (best < 0 || closest < std::min(std::abs(s[best].f), std::abs(f_next(best)))) best = i;
    }
    if (best >= 0) {
      const double a = std::abs(s[best].f), b = std::abs(f_next(best));
      const double lower = s[best].angle, upper = next(best);
      const double t = a + b > 0.0 ? a / (a + b) : 0.5;  // the secant's root
      out.push_back({goal, lower, lower + t * (upper - lower), upper, true});
      return out;
    }
  }
  std::vector<int> extrema;
  double best_value = goal == Goal::kFarthest ? 0.0 : INFINITY;
  for (int i = 0; i < n; ++i) {
    const double d = std::abs(s[i].f);
    const bool extremum = goal == Goal::kFarthest
                              ? d >= std::abs(f_prev(i)) && d >= std::abs(f_next(i))
                              : d <= std::abs(f_prev(i)) && d <= std::abs(f_next(i));
    if (!extremum) continue;
    extrema.push_back(i);
    best_value = goal == Goal::kFarthest ? std::max(best_value, d) : std::min(best_value, d);
  }
  std::erase_if(extrema, [&](int i) {
    const double d = std::abs(s[i].f);
    return goal == Goal::kFarthest ? d < best_value - margin : d > best_value + margin;
  });
  std::stable_sort(extrema.begin(), extrema.end(),
                   [&](int i, int j) { return better(goal, s[i].f, s[j].f); });
  if (static_cast<int>(extrema.size()) > max_candidates) extrema.resize(max_candidates);
  for (int i : extrema) out.push_back({goal, prev(i), s[i].angle, next(i), false});
  return out;
}

// Twice the largest interpolation bound M h^2 / 8 over the samples, M from the second
// divided differences of r - 1.
double candidate_margin(const std::vector<Sample>& s) {
  const int n = static_cast<int>(s.size());
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double a0 = i > 0 ? s[i - 1].angle : s[n - 1].angle - kTwoPi;
    const double a2 = i + 1 < n ? s[i + 1].angle : s[0].angle + kTwoPi;
    const double h1 = s[i].angle - a0, h2 = a2 - s[i].angle;
    if (!(h1 > 0.0) || !(h2 > 0.0)) continue;
    const double f0 = s[(i + n - 1) % n].f, f2 = s[(i + 1) % n].f;
    const double second = 2.0 * ((f2 - s[i].f) / h2 - (s[i].f - f0) / h1) / (h1 + h2);
    const double h = std::max(h1, h2);
    worst = std::max(worst, std::abs(second) * h * h / 8.0);
  }
  return 2.0 * worst;
}

// The best of an extremum's searches; a search that did not converge makes the stop.
LinearErrorExtremum combine(const std::vector<Search>& searches, Goal goal,
                            const std::vector<Sample>& samples, const Ellipse2& reference) {
  LinearErrorExtremum e;
  const Search* winner = nullptr;
  const Search* failed = nullptr;
  for (const Search& s : searches) {
    if (s.bracket.goal != goal) continue;
    ++e.candidates;
    e.evaluations += s.evaluations;
    e.integrations += s.integrations;
    if (!converged(s.stop) && failed == nullptr) failed = &s;
    if (s.found && (winner == nullptr || better(goal, s.best_f, winner->best_f))) winner = &s;
  }
  const auto sample = std::max_element(samples.begin(), samples.end(),
                                       [&](auto& a, auto& b) { return better(goal, b.f, a.f); });
  e.sampled_distance = std::abs(sample->f);
  e.sampled_angle = sample->angle;
  const Search* reported = failed != nullptr ? failed : winner;
  if (reported != nullptr) {
    e.stop = reported->stop;
    e.message = reported->message;
  }
  if (winner != nullptr) {
    e.found = true;
    e.point = winner->best;
    e.signed_distance = winner->best_f;
    e.distance = std::abs(winner->best_f);
    e.section_distance = distance_to_ellipse(reference, winner->best.point);
    e.lower = winner->bracket.lower;
    e.upper = winner->bracket.upper;
  } else if (e.message.empty()) {
    e.message = "no ray of the search succeeded";
  }
  return e;
}

}  // namespace

std::string to_string(ExtremumStop stop) {
  switch (stop) {
    case ExtremumStop::kAngleTolerance:
      return "angle tolerance";
    case ExtremumStop::kOnTheTrace:
      return "on the trace";
    case ExtremumStop::kConverged:
      return "converged";
    case ExtremumStop::kBracketResolved:
      return "bracket resolved";
    case ExtremumStop::kMaxEvaluations:
      return "max evaluations";
    case ExtremumStop::kRoundoffLimited:
      return "roundoff limited";
    case ExtremumStop::kRayFailed:
      return "ray failed";
    case ExtremumStop::kOptimizerFailure:
      return "optimizer failure";
  }
  return "unknown";
}

bool converged(ExtremumStop stop) {
  switch (stop) {
    case ExtremumStop::kAngleTolerance:
    case ExtremumStop::kOnTheTrace:
    case ExtremumStop::kConverged:
    case ExtremumStop::kBracketResolved:
      return true;
    default:
      return false;
  }
}

bool LinearErrorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!bisection.IsValid(error)) return false;
  if (bisection.center) {
    return fail(
        "bisection.center must be unset: the distance from the linear trace is "
        "measured on rays from its own centre");
  }
  if (!(angle_tolerance > 0.0) || !std::isfinite(angle_tolerance)) {
    return fail("angle_tolerance must be a finite number > 0, got " +
                format_number(angle_tolerance));
  }
  if (max_evaluations < 2) {
    return fail("max_evaluations must be >= 2, got " + format_number(max_evaluations));
  }
  if (!(max_spacing > 0.0) || !std::isfinite(max_spacing)) {
    return fail("max_spacing must be a finite number > 0, got " + format_number(max_spacing));
  }
  if (max_candidates < 1) {
    return fail("max_candidates must be >= 1, got " + format_number(max_candidates));
  }
  return true;
}

ExtremumStop LinearErrorSummary::stop() const {
  return !farthest.converged() || nearest.converged() ? farthest.stop : nearest.stop;
}

std::string LinearErrorSummary::BriefReport() const {
  std::ostringstream out;
  auto extremum = [&](const char* name, const LinearErrorExtremum& e) {
    out << name << " ";
    if (e.found) {
      out << "|r - 1| = " << format_number(e.distance) << " at angle "
          << format_number(e.point.angle);
    } else {
      out << "not found";
    }
    out << " (" << to_string(e.stop) << ", " << e.evaluations << " rays, " << e.candidates
        << (e.candidates == 1 ? " bracket)" : " brackets)");
  };
  out << "linear error: ";
  extremum("farthest", farthest);
  out << ", ";
  extremum("nearest", nearest);
  out << "; " << algorithm << " from " << samples << " sampled rays";
  if (filled > 0) out << " and " << filled << " filling the gaps";
  out << ", " << evaluations << " ray solves (" << integrations << " integrations), "
      << format_number(wall_seconds) << " s wall";
  return out.str();
}

LinearErrorSummary locate_linear_error(const TransitProblem& problem,
                                       const TransitBoundary& samples,
                                       const LinearErrorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("locate_linear_error: " + error);
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  if (!problem.reaches_section()) {
    throw std::invalid_argument("locate_linear_error needs the linear trace, but " +
                                problem.linear_trace(8).reason);
  }
  const Ellipse2& reference = problem.reference();
  // The samples by angle, placed against this problem's reference from their coordinates.
  std::vector<Sample> sampled;
  for (const BoundaryPoint& p : samples.points) {
    if (!p.ok) continue;
    BoundaryPoint placed = p;
    place_on_ray(reference, &placed);
    if (!std::isfinite(placed.radius) || !(placed.radius > 0.0)) continue;
    sampled.push_back({wrap(placed.angle), placed.radius - 1.0});
  }
  if (sampled.size() < 3) {
    throw std::invalid_argument(
        "locate_linear_error needs at least 3 found boundary points away from the centre, got " +
        format_number(sampled.size()));
  }
  std::stable_sort(sampled.begin(), sampled.end(),
                   [](const Sample& a, const Sample& b) { return a.angle < b.angle; });

  const int samples_used = static_cast<int>(sampled.size());
  const BisectionRaySearch rays(problem, options.bisection);
  // Gaps wider than max_spacing (failed rays, a method's uneven points) get rays of their own.
  std::vector<double> fill;
  for (std::size_t k = 0; k < sampled.size(); ++k) {
    const double from = sampled[k].angle;
    const double gap =
        (k + 1 < sampled.size() ? sampled[k + 1].angle : sampled[0].angle + kTwoPi) - from;
    const int parts = static_cast<int>(std::ceil(gap / options.max_spacing - 1e-12));
    for (int i = 1; i < parts; ++i) fill.push_back(wrap(from + gap * i / parts));
  }
  std::vector<BisectionRayPoint> filled(fill.size());
  int threads =
      detail::parallel_for(static_cast<int>(fill.size()), options.bisection.threads, [&](int k) {
        filled[static_cast<std::size_t>(k)] = rays.solve(fill[static_cast<std::size_t>(k)]);
      });
  long fill_integrations = 0;
  for (const BisectionRayPoint& ray : filled) {
    fill_integrations += ray.point.integrations;
    if (ray.point.ok) sampled.push_back({ray.point.angle, ray.point.radius - 1.0});
  }
  std::stable_sort(sampled.begin(), sampled.end(),
                   [](const Sample& a, const Sample& b) { return a.angle < b.angle; });

  const double margin = candidate_margin(sampled);
  std::vector<Bracket> brackets =
      candidates(sampled, Goal::kFarthest, margin, options.max_candidates);
  for (const Bracket& b : candidates(sampled, Goal::kNearest, margin, options.max_candidates)) {
    brackets.push_back(b);
  }
  std::vector<Search> searches(brackets.size());
  threads = std::max(threads,
                     detail::parallel_for(
                         static_cast<int>(brackets.size()), options.bisection.threads, [&](int k) {
                           searches[static_cast<std::size_t>(k)] =
                               polish(rays, brackets[static_cast<std::size_t>(k)], options);
                         }));

  LinearErrorSummary summary;
  summary.farthest = combine(searches, Goal::kFarthest, sampled, reference);
  summary.nearest = combine(searches, Goal::kNearest, sampled, reference);
  summary.algorithm = "LN_BOBYQA";
  summary.samples = samples_used;
  summary.filled = static_cast<int>(fill.size());
  summary.margin = margin;
  summary.radius_tolerance = options.bisection.tolerance;
  summary.angle_tolerance = options.angle_tolerance;
  summary.evaluations = summary.filled + summary.farthest.evaluations + summary.nearest.evaluations;
  summary.integrations = rays.start_integrations() + fill_integrations +
                         summary.farthest.integrations + summary.nearest.integrations;
  summary.threads = threads;
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return summary;
}

}  // namespace escape
