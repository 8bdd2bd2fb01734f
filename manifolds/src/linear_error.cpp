#include "escape/manifolds/linear_error.hpp"

#include <Eigen/QR>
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
#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/manifolds/bisection_boundary.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "escape/manifolds/format_vector.hpp"
#include "parallel_for.hpp"
#include "planar_transit.hpp"

namespace escape {
namespace {

using Eigen::VectorXd;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

enum class Goal { kFarthest, kNearest };

// The problem's rays, whichever stack solves them: by angle on the circle (n = 2), by
// direction on a sphere (n > 2), and the distance of a point from the trace in section
// coordinates.
struct RaySource {
  int dimension = 2;
  std::function<BisectionRayPoint(double)> at_angle;
  std::function<BisectionRayPoint(const VectorXd&)> at_direction;
  std::function<double(const BoundaryPoint&)> section_distance;
  long start_integrations = 0;
};

// A found point of the samples: its direction (by angle on the circle) and r - 1.
struct Sample {
  double angle = 0.0;  // n = 2: in [0, 2 pi)
  double f = 0.0;      // r - 1
  VectorXd u;          // n > 2: unit
};

// One local search: where it may look, where it starts, and what it minimizes. On the
// circle the angles [lower, upper]; on a sphere the box |t_i| <= radius around `centre`.
struct Bracket {
  Goal goal = Goal::kFarthest;
  double lower = 0.0;
  double start = 0.0;
  double upper = 0.0;
  bool crossing = false;  // nearest: r - 1 changes sign in the bracket
  // n > 2: the start direction, the chart's origin, and the box's half width rho; for a
  // crossing the arc from centre to `toward`, by its angle s in [lower, upper] = [0, arc].
  VectorXd centre;
  double radius = 0.0;
  VectorXd toward;
  int sample = -1;  // the sample it starts from (the crossing's first one)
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
using Objective = std::function<double(const std::vector<double>&)>;
double call_objective(const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
  return (*static_cast<const Objective*>(data))(x);
}

// The geodesic normal coordinates centred on u0: u(t) = cos|t| u0 + sin|t| T t / |t|.
struct SphereChart {
  VectorXd origin;
  Eigen::MatrixXd tangent;  // n x (n - 1), orthonormal, orthogonal to origin

  explicit SphereChart(const VectorXd& u0) : origin(u0) {
    const Eigen::Index n = u0.size();
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(u0).householderQ();
    tangent = q.rightCols(n - 1);  // the first column is +-u0
  }
  VectorXd direction(const std::vector<double>& t) const {
    const Eigen::Map<const VectorXd> v(t.data(), static_cast<Eigen::Index>(t.size()));
    const double angle = v.norm();
    if (angle == 0.0) return origin;
    const VectorXd u = std::cos(angle) * origin + (std::sin(angle) / angle) * (tangent * v);
    return u / u.norm();
  }
};

// The angle between two unit vectors (accurate for small angles too).
double arc(const VectorXd& a, const VectorXd& b) {
  return 2.0 * std::atan2((a - b).norm(), (a + b).norm());
}

// The point a fraction t of the way from a to b along their great circle.
VectorXd slerp(const VectorXd& a, const VectorXd& b, double t) {
  const double angle = arc(a, b);
  if (!(angle > 0.0)) return a;
  const VectorXd u = (std::sin((1.0 - t) * angle) * a + std::sin(t * angle) * b) / std::sin(angle);
  return u / u.norm();
}

// Polishes one bracket with LN_BOBYQA (see the header for the objectives and stops).
Search polish(const RaySource& source, const Bracket& bracket, const LinearErrorOptions& options) {
  Search out;
  out.bracket = bracket;
  const double tolerance = options.bisection.tolerance;
  const bool circle = source.dimension == 2;
  // A crossing on a sphere is searched along the great circle between its two samples, by
  // the angle from the first, as a crossing on the circle is.
  const bool arc_only = !circle && bracket.crossing;
  const std::optional<SphereChart> chart =
      circle || arc_only ? std::nullopt : std::optional<SphereChart>(SphereChart(bracket.centre));
  // One ray solve at the angle (circle) or the chart's coordinates t (sphere): r - 1, or
  // nothing where the ray failed.
  auto evaluate = [&](const std::vector<double>& x) -> std::optional<double> {
    BisectionRayPoint ray;
    std::string where;
    if (circle) {
      ray = source.at_angle(wrap(x[0]));
      where = "angle " + format_number(wrap(x[0]));
    } else {
      const VectorXd u = arc_only ? slerp(bracket.centre, bracket.toward, x[0] / bracket.upper)
                                  : chart->direction(x);
      ray = source.at_direction(u);
      where = "direction " + format_vector(u);
    }
    ++out.evaluations;
    out.integrations += ray.point.integrations;
    if (!ray.point.ok) {
      out.message = "ray at " + where + " failed: " + ray.point.failure;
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

  const bool one_angle = circle || arc_only;
  const int variables = one_angle ? 1 : source.dimension - 1;
  const double width = one_angle ? bracket.upper - bracket.lower : 2.0 * bracket.radius;
  const std::vector<double> origin(static_cast<std::size_t>(variables),
                                   one_angle ? bracket.start : 0.0);
  if (!(width > options.angle_tolerance)) {
    out.stop = evaluate(origin) ? ExtremumStop::kBracketResolved : ExtremumStop::kRayFailed;
    if (out.stop == ExtremumStop::kBracketResolved) {
      out.message = "the bracket is narrower than the angle tolerance";
    }
    return out;
  }

  bool ray_failed = false;
  const Objective objective = [&](const std::vector<double>& x) {
    const std::optional<double> f = evaluate(x);
    if (!f) {
      ray_failed = true;
      throw nlopt::forced_stop();
    }
    if (bracket.goal == Goal::kNearest && bracket.crossing) return *f * *f;
    return std::abs(*f);
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(variables));
  opt.set_xtol_abs(options.angle_tolerance);
  opt.set_maxeval(options.max_evaluations);
  std::vector<double> x;
  if (one_angle) {
    opt.set_lower_bounds(bracket.lower);
    opt.set_upper_bounds(bracket.upper);
    const double room = std::min(bracket.start - bracket.lower, bracket.upper - bracket.start);
    opt.set_initial_step(room > 0.0 ? 0.5 * room : 0.25 * width);
    x = {std::clamp(bracket.start, bracket.lower, bracket.upper)};
  } else {
    opt.set_lower_bounds(std::vector<double>(origin.size(), -bracket.radius));
    opt.set_upper_bounds(std::vector<double>(origin.size(), bracket.radius));
    opt.set_initial_step(0.5 * bracket.radius);
    x = origin;
  }
  void* data = const_cast<Objective*>(&objective);
  if (bracket.goal == Goal::kFarthest) {
    opt.set_max_objective(call_objective, data);
  } else {
    opt.set_min_objective(call_objective, data);
    if (bracket.crossing) opt.set_stopval(tolerance * tolerance);
  }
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

// The samples that are local extrema of |r - 1| (by `is_extremum`, over their neighbours)
// within `margin` of the best of them, best first, at most max_candidates.
template <class IsExtremum>
std::vector<int> best_extrema(const std::vector<Sample>& s, Goal goal, double margin,
                              int max_candidates, IsExtremum is_extremum) {
  std::vector<int> extrema;
  double best_value = goal == Goal::kFarthest ? 0.0 : INFINITY;
  for (int i = 0; i < static_cast<int>(s.size()); ++i) {
    if (!is_extremum(i)) continue;
    const double d = std::abs(s[i].f);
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
  return extrema;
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
      out.push_back({goal, lower, lower + t * (upper - lower), upper, true, {}, 0.0, {}, best});
      return out;
    }
  }
  const std::vector<int> extrema = best_extrema(s, goal, margin, max_candidates, [&](int i) {
    const double d = std::abs(s[i].f);
    return goal == Goal::kFarthest ? d >= std::abs(f_prev(i)) && d >= std::abs(f_next(i))
                                   : d <= std::abs(f_prev(i)) && d <= std::abs(f_next(i));
  });
  for (int i : extrema) out.push_back({goal, prev(i), s[i].angle, next(i), false, {}, 0.0, {}, i});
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

// --- The sphere S^(n-1), n > 2: neighbours by angle.

// Each sample's k nearest other samples, nearest first, with their angles.
struct Neighbours {
  std::vector<std::vector<int>> index;
  std::vector<std::vector<double>> angle;
};

Neighbours nearest_neighbours(const std::vector<Sample>& s, int k) {
  const int m = static_cast<int>(s.size());
  k = std::min(k, m - 1);
  Neighbours out;
  out.index.resize(s.size());
  out.angle.resize(s.size());
  // By -u_i . u_j (the angle grows with it), the angle itself only for the k nearest.
  std::vector<std::pair<double, int>> all;
  for (int i = 0; i < m; ++i) {
    all.clear();
    for (int j = 0; j < m; ++j) {
      if (j != i) all.emplace_back(-s[i].u.dot(s[j].u), j);
    }
    std::partial_sort(all.begin(), all.begin() + k, all.end());
    for (int a = 0; a < k; ++a) {
      out.index[i].push_back(all[a].second);
      out.angle[i].push_back(arc(s[i].u, s[all[a].second].u));
    }
  }
  return out;
}

// Twice the largest interpolation bound M h^2 / 8 over the samples (see the header): M from
// the second divided differences along the pairs of neighbours on opposite sides of a
// sample (tangent directions more than 120 degrees apart), h its farthest neighbour.
double sphere_margin(const std::vector<Sample>& s, const Neighbours& nb) {
  double worst = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::vector<int>& near = nb.index[i];
    if (near.empty()) continue;
    std::vector<VectorXd> tangent;
    for (const int j : near) {
      const VectorXd t = s[j].u - s[i].u.dot(s[j].u) * s[i].u;
      tangent.push_back(t / t.norm());
    }
    double second = 0.0;
    for (std::size_t a = 0; a < near.size(); ++a) {
      for (std::size_t b = a + 1; b < near.size(); ++b) {
        if (!(tangent[a].dot(tangent[b]) < -0.5)) continue;
        const double h1 = nb.angle[i][a], h2 = nb.angle[i][b];
        if (!(h1 > 0.0) || !(h2 > 0.0)) continue;
        const double f0 = s[near[a]].f, f2 = s[near[b]].f;
        second =
            std::max(second, std::abs(2.0 * ((f2 - s[i].f) / h2 - (s[i].f - f0) / h1) / (h1 + h2)));
      }
    }
    const double h = nb.angle[i].back();
    worst = std::max(worst, second * h * h / 8.0);
  }
  return 2.0 * worst;
}

// The sphere's candidates (see the header), as the circle's.
std::vector<Bracket> sphere_candidates(const std::vector<Sample>& s, const Neighbours& nb,
                                       Goal goal, double margin, int max_candidates,
                                       int dimension) {
  const int m = static_cast<int>(s.size());
  // The chart u(t) stays one-to-one while |t| < pi: the box's corners |t| = rho sqrt(n - 1).
  const double largest = 0.9 * std::numbers::pi / std::sqrt(static_cast<double>(dimension - 1));
  auto neighbourhood = [&](int i) {
    const std::vector<double>& a = nb.angle[static_cast<std::size_t>(i)];
    const std::size_t k = std::min(a.size(), static_cast<std::size_t>(dimension)) - 1;
    return std::min(a[k], largest);
  };
  std::vector<Bracket> out;
  if (goal == Goal::kNearest) {
    int best_i = -1, best_j = -1;
    double best_closest = INFINITY;
    for (int i = 0; i < m; ++i) {
      for (const int j : nb.index[static_cast<std::size_t>(i)]) {
        if (j < i || s[i].f * s[j].f > 0.0) continue;
        const double closest = std::min(std::abs(s[i].f), std::abs(s[j].f));
        if (closest < best_closest) {
          best_closest = closest;
          best_i = i;
          best_j = j;
        }
      }
    }
    if (best_i >= 0) {
      const double a = std::abs(s[best_i].f), b = std::abs(s[best_j].f);
      const double t = a + b > 0.0 ? a / (a + b) : 0.5;  // the secant's root
      Bracket bracket;
      bracket.goal = goal;
      bracket.crossing = true;
      bracket.centre = s[best_i].u;
      bracket.toward = s[best_j].u;
      bracket.lower = 0.0;
      bracket.upper = arc(s[best_i].u, s[best_j].u);
      bracket.start = t * bracket.upper;
      bracket.radius = bracket.upper;
      bracket.sample = best_i;
      out.push_back(std::move(bracket));
      return out;
    }
  }
  const std::vector<int> extrema = best_extrema(s, goal, margin, max_candidates, [&](int i) {
    const double d = std::abs(s[i].f);
    for (const int j : nb.index[static_cast<std::size_t>(i)]) {
      const double other = std::abs(s[j].f);
      if (goal == Goal::kFarthest ? d < other : d > other) return false;
    }
    return true;
  });
  for (const int i : extrema) {
    Bracket bracket;
    bracket.goal = goal;
    bracket.centre = s[i].u;
    bracket.radius = neighbourhood(i);
    bracket.sample = i;
    out.push_back(std::move(bracket));
  }
  return out;
}

// The probes of the sphere's gaps farther than max_spacing / 2 from every direction so far
// (greedily: each one chosen counts for the next).
std::vector<VectorXd> sphere_gaps(const std::vector<Sample>& s, int dimension, double max_spacing) {
  std::vector<VectorXd> out;
  if (!(max_spacing < std::numbers::pi)) return out;
  const int probes = std::max(1024, 8 * static_cast<int>(s.size()));
  // Within max_spacing / 2 of a ray: p . u >= cos(max_spacing / 2) (the first one ends the
  // search for that probe).
  const double covered = std::cos(0.5 * max_spacing);
  for (const VectorXd& p : sphere_directions(dimension, probes)) {
    const bool near_a_sample =
        std::any_of(s.begin(), s.end(), [&](const Sample& q) { return p.dot(q.u) >= covered; });
    if (near_a_sample || std::any_of(out.begin(), out.end(),
                                     [&](const VectorXd& q) { return p.dot(q) >= covered; })) {
      continue;
    }
    out.push_back(p);
  }
  return out;
}

// The best of an extremum's searches; a search that did not converge makes the stop.
LinearErrorExtremum combine(const std::vector<Search>& searches, Goal goal,
                            const std::vector<Sample>& samples, const RaySource& source) {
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
  if (source.dimension == 2) {
    e.sampled_angle = sample->angle;
    e.sampled_direction = Eigen::Vector2d(std::cos(sample->angle), std::sin(sample->angle));
  } else {
    e.sampled_direction = sample->u;
  }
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
    e.section_distance = source.section_distance(winner->best);
    e.lower = winner->bracket.lower;
    e.upper = winner->bracket.upper;
    e.neighbourhood = winner->bracket.radius;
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
  if (max_spacing && (!(*max_spacing > 0.0) || !std::isfinite(*max_spacing))) {
    return fail("max_spacing must be a finite number > 0, got " + format_number(*max_spacing));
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
      out << "|r - 1| = " << format_number(e.distance);
      if (dimension == 2) {
        out << " at angle " << format_number(e.point.angle);
      } else {
        out << " in direction " << format_vector(e.point.direction);
      }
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

namespace {

// The one search for every dimension: the samples (angles on the circle, directions on a
// sphere), their gaps filled, the candidates polished (see the header).
LinearErrorSummary locate(const RaySource& source, std::vector<Sample> sampled,
                          const LinearErrorOptions& options,
                          std::chrono::steady_clock::time_point start, std::clock_t cpu_start) {
  const bool circle = source.dimension == 2;
  const double max_spacing = options.max_spacing.value_or(
      circle ? LinearErrorOptions::kCircleMaxSpacing : LinearErrorOptions::kSphereMaxSpacing);
  const int samples_used = static_cast<int>(sampled.size());
  auto by_angle = [&] {
    std::stable_sort(sampled.begin(), sampled.end(),
                     [](const Sample& a, const Sample& b) { return a.angle < b.angle; });
  };
  // Gaps wider than max_spacing (failed rays, a method's uneven points) get rays of their own.
  std::vector<double> fill;
  std::vector<VectorXd> fill_directions;
  if (circle) {
    by_angle();
    for (std::size_t k = 0; k < sampled.size(); ++k) {
      const double from = sampled[k].angle;
      const double gap =
          (k + 1 < sampled.size() ? sampled[k + 1].angle : sampled[0].angle + kTwoPi) - from;
      const int parts = static_cast<int>(std::ceil(gap / max_spacing - 1e-12));
      for (int i = 1; i < parts; ++i) fill.push_back(wrap(from + gap * i / parts));
    }
  } else {
    fill_directions = sphere_gaps(sampled, source.dimension, max_spacing);
  }
  const int fill_count = static_cast<int>(circle ? fill.size() : fill_directions.size());
  std::vector<BisectionRayPoint> filled(static_cast<std::size_t>(fill_count));
  int threads = detail::parallel_for(fill_count, options.bisection.threads, [&](int k) {
    const auto i = static_cast<std::size_t>(k);
    filled[i] = circle ? source.at_angle(fill[i]) : source.at_direction(fill_directions[i]);
  });
  long fill_integrations = 0;
  for (const BisectionRayPoint& ray : filled) {
    fill_integrations += ray.point.integrations;
    if (!ray.point.ok) continue;
    if (circle) {
      sampled.push_back({ray.point.angle, ray.point.radius - 1.0, {}});
    } else {
      sampled.push_back({0.0, ray.point.radius - 1.0, ray.point.direction});
    }
  }

  double margin = 0.0;
  std::vector<Bracket> brackets;
  if (circle) {
    by_angle();
    margin = candidate_margin(sampled);
    brackets = candidates(sampled, Goal::kFarthest, margin, options.max_candidates);
    for (const Bracket& b : candidates(sampled, Goal::kNearest, margin, options.max_candidates)) {
      brackets.push_back(b);
    }
  } else {
    const Neighbours neighbours = nearest_neighbours(sampled, 2 * source.dimension);
    margin = sphere_margin(sampled, neighbours);
    brackets = sphere_candidates(sampled, neighbours, Goal::kFarthest, margin,
                                 options.max_candidates, source.dimension);
    for (Bracket& b : sphere_candidates(sampled, neighbours, Goal::kNearest, margin,
                                        options.max_candidates, source.dimension)) {
      brackets.push_back(std::move(b));
    }
  }
  std::vector<Search> searches(brackets.size());
  threads = std::max(threads,
                     detail::parallel_for(
                         static_cast<int>(brackets.size()), options.bisection.threads, [&](int k) {
                           searches[static_cast<std::size_t>(k)] =
                               polish(source, brackets[static_cast<std::size_t>(k)], options);
                         }));

  LinearErrorSummary summary;
  summary.farthest = combine(searches, Goal::kFarthest, sampled, source);
  summary.nearest = combine(searches, Goal::kNearest, sampled, source);
  summary.algorithm = "LN_BOBYQA";
  summary.dimension = source.dimension;
  summary.samples = samples_used;
  summary.filled = fill_count;
  summary.max_spacing = max_spacing;
  summary.margin = margin;
  summary.radius_tolerance = options.bisection.tolerance;
  summary.angle_tolerance = options.angle_tolerance;
  summary.evaluations = summary.filled + summary.farthest.evaluations + summary.nearest.evaluations;
  summary.integrations = source.start_integrations + fill_integrations +
                         summary.farthest.integrations + summary.nearest.integrations;
  summary.threads = threads;
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return summary;
}

// Valid options and a linear trace to measure from (`reason`: why the trace is empty).
void require_a_start(const LinearErrorOptions& options, bool reaches_section,
                     const std::function<std::string()>& reason) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("locate_linear_error: " + error);
  if (!reaches_section) {
    throw std::invalid_argument("locate_linear_error needs the linear trace, but " + reason());
  }
}

void require_samples(std::size_t found, std::size_t needed) {
  if (found < needed) {
    throw std::invalid_argument("locate_linear_error needs at least " + format_number(needed) +
                                " found boundary points away from the centre, got " +
                                format_number(found));
  }
}

// A planar problem: the samples by angle in its reference ellipse's symmetric frame.
LinearErrorSummary locate_planar(const TransitProblem& problem, const PlanarTransit& planar,
                                 const TransitBoundary& samples,
                                 const LinearErrorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  require_a_start(options, problem.reaches_section(),
                  [&] { return planar.linear_trace(8).reason; });
  const Ellipse2& reference = planar.reference();
  // The samples by angle, placed against this problem's reference from their coordinates.
  std::vector<Sample> sampled;
  for (const BoundaryPoint& p : samples.points) {
    if (!p.ok) continue;
    BoundaryPoint placed = p;
    place_on_ray(reference, &placed);
    if (!std::isfinite(placed.radius) || !(placed.radius > 0.0)) continue;
    sampled.push_back({wrap(placed.angle), placed.radius - 1.0, {}});
  }
  require_samples(sampled.size(), 3);
  const auto rays = std::make_shared<const BisectionRaySearch>(problem, options.bisection);
  RaySource source;
  source.dimension = 2;
  source.at_angle = [rays](double angle) { return rays->solve(angle); };
  source.section_distance = [&reference](const BoundaryPoint& p) {
    return distance_to_ellipse(reference, p.point);
  };
  source.start_integrations = rays->start_integrations();
  return locate(source, std::move(sampled), options, start, cpu_start);
}

// Any other problem: the samples by direction in the trace's principal frame.
LinearErrorSummary locate_general(const TransitProblem& problem, const TransitBoundary& samples,
                                  const LinearErrorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  require_a_start(options, problem.reaches_section(),
                  [&] { return problem.linear_trace().reason; });
  const HyperEllipsoid& reference = problem.linear_trace().ellipsoid;
  const int n = reference.dimension();
  // E = axes diag(semi_axes), the rays' map of an N-DOF problem (bisection_boundary.hpp); axes is
  // orthogonal.
  const Eigen::MatrixXd map = reference.axes * reference.semi_axes.asDiagonal();
  const Eigen::MatrixXd inverse =
      reference.semi_axes.cwiseInverse().asDiagonal() * reference.axes.transpose();
  // The samples by direction, placed against the trace from their coordinates.
  std::vector<Sample> sampled;
  for (const BoundaryPoint& p : samples.points) {
    if (!p.ok || p.point.size() != n) continue;
    const VectorXd w = inverse * (p.point - reference.center);
    const double r = w.norm();
    if (!std::isfinite(r) || !(r > 0.0)) continue;
    const VectorXd u = w / r;
    sampled.push_back({n == 2 ? wrap(std::atan2(u[1], u[0])) : 0.0, r - 1.0, u});
  }
  require_samples(sampled.size(), n == 2 ? 3 : static_cast<std::size_t>(n) + 1);
  const auto rays = std::make_shared<const BisectionRaySearch>(problem, options.bisection);
  RaySource source;
  source.dimension = n;
  source.at_direction = [rays](const VectorXd& u) { return rays->solve(u); };
  source.at_angle = [rays](double angle) { return rays->solve(angle); };
  source.section_distance = [map](const BoundaryPoint& p) {
    return std::abs(p.radius - 1.0) * (map * p.direction).norm();
  };
  source.start_integrations = rays->start_integrations();
  return locate(source, std::move(sampled), options, start, cpu_start);
}

}  // namespace

LinearErrorSummary locate_linear_error(const TransitProblem& problem,
                                       const TransitBoundary& samples,
                                       const LinearErrorOptions& options) {
  if (const PlanarTransit* planar = detail::planar_form(problem)) {
    return locate_planar(problem, *planar, samples, options);
  }
  return locate_general(problem, samples, options);
}

}  // namespace escape
