#include "escape/continuation/continuation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "escape/continuation/newton_corrector.hpp"
#include "escape/core/cancellation.hpp"
#include "escape/core/format.hpp"
#include "escape/core/root_finding.hpp"
#include "evaluation.hpp"
#include "tangent.hpp"

namespace escape {
namespace {

using Vector = Eigen::VectorXd;

std::string format(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

// How many eigenvalues are unstable, split by real and complex ones: the split tells a
// real eigenvalue through zero from a complex pair through the imaginary axis.
struct StabilityCounts {
  int unstable = 0;
  int unstable_real = 0;
  int unstable_complex = 0;
};

// A corrected point of the branch with everything the engine needs to go on from it.
struct Node {
  Vector y;        // (x, s)
  Vector tangent;  // unit, oriented along the direction of travel
  int iterations = 0;
  double residual = 0.0;
  double step = 0.0;  // pseudo-arclength from the previous accepted point
  Eigen::VectorXcd eigenvalues;
  std::optional<StabilityCounts> counts;

  double s() const { return y(y.size() - 1); }
  double ds() const { return tangent(tangent.size() - 1); }
};

// One point found at a pseudo-arclength sigma from the previous point (or a reason why not).
struct Trial {
  std::optional<Node> node;
  std::string failure;
};

// A special point met on a step, with the final bracket of its location along the
// pseudo-arclength from the step's first point.
struct Located {
  double lower = 0.0;
  double upper = 0.0;
  SpecialPoint point;
};

// One end of the values the branch may take: parameter_min / max or the end of the
// parameter range, whichever is tighter.
struct ParameterEnd {
  double value = 0.0;  // +-inf: no end
  // Landed on exactly when the branch gets there; false for an excluded end of the range,
  // which is only approached.
  bool landing = true;
  ContinuationStopReason reason = ContinuationStopReason::kParameterLeftBounds;
  std::string name;  // "parameter_min = 0", "the lower bound 0 of c_h (its range: >= 0)"

  bool finite() const { return std::isfinite(value); }
};

class BranchTracer {
 public:
  BranchTracer(const ContinuationProblem& problem, const ContinuationOptions& options,
               const Corrector& corrector, Eigen::Index dimension)
      : problem_(problem),
        options_(options),
        corrector_(corrector),
        n_(dimension),
        lower_(end_of(false)),
        upper_(end_of(true)) {}

  Branch run(const Vector& x0, double s0);

 private:
  CorrectionResult correct(const Vector& guess, const HyperplaneConstraint& constraint);
  // Completes a converged correction into a node: tangent oriented by that of `from` (the
  // previous point), step size from `from`, stability.
  Trial complete(const CorrectionResult& correction, const Node& from);
  Trial on_hyperplane(const Vector& guess, const HyperplaneConstraint& constraint,
                      const Node& from);
  Trial at_arclength(const Node& from, double sigma);
  Trial inside_bracket(const Node& from, double a, double b, double* sigma);
  Trial at_parameter(const Node& from, const Node& to, double s);
  bool add_stability(Node& node) const;

  std::optional<Node> closure(const Node& from, const Node& to);
  void locate_fold(const Node& from, const Node& to, std::vector<Located>* found);
  void locate_stability_change(const Node& from, const Node& to, std::vector<Located>* found);

  ParameterEnd end_of(bool upper) const;
  // Beyond `end` (on it too for an excluded one)?
  static bool beyond(const ParameterEnd& end, bool upper, double s) {
    const double past = upper ? s - end.value : end.value - s;
    return past > 0.0 || (!end.landing && past == 0.0);
  }
  std::string reached(const ParameterEnd& end) const;
  // Shortens *h so that the predictor goes at most halfway to an excluded end the branch
  // is heading for; false (and the branch stops) once it is within min_step of that end.
  bool approach_excluded_ends(const Node& current, double* h);

  void record(const Node& node);
  void stop(ContinuationStopReason reason, std::string message);
  HyperplaneConstraint parameter_constraint(const Vector& anchor) const;
  std::string parameter_text(double s) const { return problem_.parameter_name + " = " + format(s); }

  const ContinuationProblem& problem_;
  const ContinuationOptions& options_;
  const Corrector& corrector_;
  const Eigen::Index n_;
  const ParameterEnd lower_;
  const ParameterEnd upper_;
  Branch branch_;
  Node start_;
  bool stopped_ = false;
};

CorrectionResult BranchTracer::correct(const Vector& guess,
                                       const HyperplaneConstraint& constraint) {
  CorrectionResult result = corrector_.correct(problem_, guess, constraint, options_.corrector);
  branch_.summary.newton_iterations += result.iterations;
  return result;
}

HyperplaneConstraint BranchTracer::parameter_constraint(const Vector& anchor) const {
  return {Vector::Unit(n_ + 1, n_), anchor};
}

bool BranchTracer::add_stability(Node& node) const {
  if (!problem_.stability) return true;
  Eigen::VectorXcd eig = problem_.stability(node.y.head(n_), node.s());
  if (!eig.allFinite()) return false;
  std::vector<std::complex<double>> sorted(eig.data(), eig.data() + eig.size());
  double scale = 1.0;
  for (const auto& value : sorted) scale = std::max(scale, std::abs(value));
  const double bound = options_.stability_tolerance * scale;
  // Real parts that agree to the tolerance count as equal (e.g. all four are -c_h / 2 under
  // uniform drag), so that round-off does not reorder pairs; rounding to a grid keeps the
  // comparison a strict weak order.
  const auto real_key = [bound](const std::complex<double>& v) {
    return std::round(v.real() / bound);
  };
  std::sort(sorted.begin(), sorted.end(), [&real_key](const auto& a, const auto& b) {
    const double ka = real_key(a), kb = real_key(b);
    return ka != kb ? ka > kb : a.imag() > b.imag();
  });
  StabilityCounts counts;
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    eig(i) = sorted[static_cast<std::size_t>(i)];
    if (eig(i).real() > bound) {
      ++counts.unstable;
      ++(std::abs(eig(i).imag()) <= bound ? counts.unstable_real : counts.unstable_complex);
    }
  }
  node.eigenvalues = std::move(eig);
  node.counts = counts;
  return true;
}

Trial BranchTracer::complete(const CorrectionResult& correction, const Node& from) {
  Trial trial;
  if (!correction.converged()) {
    trial.failure = correction.message;
    return trial;
  }
  const detail::Evaluation e = detail::evaluate(problem_, correction.solution, true);
  if (!e.ok) {
    trial.failure = e.failure + " at the corrected point";
    return trial;
  }
  const std::optional<Vector> tangent = detail::tangent_from(e.jacobian, from.tangent);
  if (!tangent) {
    trial.failure = "no tangent at the corrected point (singular bordered Jacobian)";
    return trial;
  }
  Node node;
  node.y = correction.solution;
  node.tangent = *tangent;
  node.iterations = correction.iterations;
  node.residual = detail::max_abs(e.residual);
  node.step = from.tangent.dot(node.y - from.y);
  if (!add_stability(node)) {
    trial.failure = "the stability callback returned a non-finite eigenvalue";
    return trial;
  }
  trial.node = std::move(node);
  return trial;
}

Trial BranchTracer::on_hyperplane(const Vector& guess, const HyperplaneConstraint& constraint,
                                  const Node& from) {
  return complete(correct(guess, constraint), from);
}

Trial BranchTracer::at_arclength(const Node& from, double sigma) {
  const Vector predictor = from.y + sigma * from.tangent;
  return on_hyperplane(predictor, {from.tangent, predictor}, from);
}

// A point at *sigma in the bracket (a, b) of a special point; if the correction fails there
// (it can land exactly on a singular point, e.g. the branch point a bisection is after),
// two points off the middle are tried before giving up, and *sigma is where it worked.
Trial BranchTracer::inside_bracket(const Node& from, double a, double b, double* sigma) {
  Trial trial = at_arclength(from, *sigma);
  for (const double fraction : {0.382, 0.618}) {
    if (trial.node) break;
    *sigma = a + fraction * (b - a);
    trial = at_arclength(from, *sigma);
  }
  return trial;
}

// The natural-parameter solve onto s exactly: the guess interpolates the two points, the
// constraint fixes s, and s is set to the exact value afterwards (Newton leaves it within
// round-off), the residual being re-evaluated there.
Trial BranchTracer::at_parameter(const Node& from, const Node& to, double s) {
  const double alpha = (s - from.s()) / (to.s() - from.s());
  Vector guess = from.y + alpha * (to.y - from.y);
  guess(n_) = s;
  CorrectionResult correction = correct(guess, parameter_constraint(guess));
  if (correction.converged()) {
    correction.solution(n_) = s;
    const detail::Evaluation e = detail::evaluate(problem_, correction.solution, false);
    correction.residual = e.ok ? detail::max_abs(e.residual) : correction.residual;
    if (!e.ok || correction.residual > options_.corrector.residual_tolerance) {
      correction.stop = e.ok ? CorrectionStop::kMaxIterations : CorrectionStop::kEvaluationFailed;
      correction.message =
          "the residual at " + parameter_text(s) + " exactly is " + format(correction.residual);
    }
  }
  return complete(correction, from);
}

// The branch has come round when it crosses the hyperplane through the start orthogonal to
// the start tangent from behind, close to the start; the correction on that hyperplane then
// has to land on the start itself.
std::optional<Node> BranchTracer::closure(const Node& from, const Node& to) {
  const double g_from = start_.tangent.dot(from.y - start_.y);
  const double g_to = start_.tangent.dot(to.y - start_.y);
  if (!(g_from < 0.0 && g_to >= 0.0)) return std::nullopt;
  const double chord = (to.y - from.y).norm();
  const double near = 2.0 * chord + options_.closure_tolerance;
  if ((from.y - start_.y).norm() > near || (to.y - start_.y).norm() > near) return std::nullopt;
  const Vector guess = from.y + (g_from / (g_from - g_to)) * (to.y - from.y);
  Trial trial = on_hyperplane(guess, {start_.tangent, start_.y}, from);
  if (!trial.node || (trial.node->y - start_.y).norm() > options_.closure_tolerance) {
    return std::nullopt;
  }
  return trial.node;
}

SpecialPoint make_special(SpecialPointType type, const Node& node, int step, Eigen::Index n) {
  SpecialPoint point;
  point.type = type;
  point.parameter = node.s();
  point.state = node.y.head(n);
  point.tangent = node.tangent;
  point.step = step;
  return point;
}

// ds/d(arclength) changes sign between `from` and `to` (or vanishes at `to`): find its zero
// along the arclength with the bracketing root finder. An exact zero of ds is the fold
// itself: the bracket collapses onto it (width 0). A correction that fails inside the
// bracket ends the location (not located) at the better end of the last bracket.
void BranchTracer::locate_fold(const Node& from, const Node& to, std::vector<Located>* found) {
  std::vector<std::pair<double, Node>> nodes = {{0.0, from}, {to.step, to}};  // by arclength
  auto ds_at = [&](double sigma) {
    const Trial trial = at_arclength(from, sigma);
    if (!trial.node) return std::numeric_limits<double>::quiet_NaN();
    nodes.emplace_back(sigma, *trial.node);
    return trial.node->ds();
  };
  RootOptions location;
  location.absolute_tolerance = options_.location_tolerance;
  location.relative_tolerance = 0.0;
  location.max_iterations = options_.max_location_iterations;
  const RootSummary root = find_root(ds_at, 0.0, to.step, from.ds(), to.ds(), location);
  const auto at_root = std::find_if(nodes.begin(), nodes.end(),
                                    [&](const auto& node) { return node.first == root.root; });
  Located fold{root.bracket.lower, root.bracket.upper,
               make_special(SpecialPointType::kFold, at_root->second,
                            static_cast<int>(branch_.points.size()), n_)};
  fold.point.located = root.converged();
  fold.point.arclength_bracket = root.bracket.width();
  found->push_back(std::move(fold));
}

// The unstable count differs between `from` and `to`: bisect on the count along the
// arclength, then name the change from the counts on the two sides of the final bracket.
void BranchTracer::locate_stability_change(const Node& from, const Node& to,
                                           std::vector<Located>* found) {
  Node before = from, after = to;
  double a = 0.0, b = to.step;
  bool located = false;
  for (int iteration = 0; iteration < options_.max_location_iterations; ++iteration) {
    if (std::abs(b - a) <= options_.location_tolerance) {
      located = true;
      break;
    }
    double c = 0.5 * (a + b);
    const Trial trial = inside_bracket(from, a, b, &c);
    if (!trial.node) break;
    if (trial.node->counts->unstable == before.counts->unstable) {
      a = c;
      before = *trial.node;
    } else {
      b = c;
      after = *trial.node;
    }
  }
  const int real_change = after.counts->unstable_real - before.counts->unstable_real;
  const int complex_change = after.counts->unstable_complex - before.counts->unstable_complex;
  SpecialPointType type = SpecialPointType::kStabilityChange;
  if (std::abs(real_change) == 1 && complex_change == 0) {
    type = SpecialPointType::kBranchSaddleNode;
  } else if (real_change == 0 && std::abs(complex_change) == 2) {
    type = SpecialPointType::kHopf;
  }
  Located change{a, b, make_special(type, after, static_cast<int>(branch_.points.size()), n_)};
  change.point.located = located;
  change.point.arclength_bracket = b - a;
  change.point.unstable_before = before.counts->unstable;
  change.point.unstable_after = after.counts->unstable;
  change.point.eigenvalues = after.eigenvalues;
  found->push_back(std::move(change));
}

// The order of two special points met on one step: by their brackets. A fold and a
// stability change whose brackets overlap are one event to the resolution of the location
// (at a saddle-node the real eigenvalue through zero is what turns the branch back), listed
// stability change first, whichever path each location took inside its bracket.
bool comes_before(const Located& a, const Located& b) {
  if (a.upper < b.lower) return true;
  if (b.upper < a.lower) return false;
  return a.point.type != SpecialPointType::kFold && b.point.type == SpecialPointType::kFold;
}

ParameterEnd BranchTracer::end_of(bool upper) const {
  const ParameterRange& range = options_.parameter_range;
  const std::optional<double>& bound = upper ? range.upper : range.lower;
  const bool included = upper ? range.upper_inclusive : range.lower_inclusive;
  const double user = upper ? options_.parameter_max : options_.parameter_min;
  ParameterEnd end;
  // The range's end where it is tighter than the user's bound, or as tight and excluded
  // (the user's bound could not be landed on then).
  if (bound && ((upper ? *bound < user : *bound > user) || (*bound == user && !included))) {
    end.value = *bound;
    end.landing = included;
    end.reason = ContinuationStopReason::kParameterRangeEnd;
    end.name = std::string(included ? "the " : "the excluded ") + (upper ? "upper" : "lower") +
               " bound " + format(*bound) + " of " + problem_.parameter_name +
               " (its range: " + range.text() + ")";
    return end;
  }
  end.value = user;
  end.name = (upper ? "parameter_max = " : "parameter_min = ") + format(user);
  return end;
}

std::string BranchTracer::reached(const ParameterEnd& end) const {
  return end.reason == ContinuationStopReason::kParameterRangeEnd
             ? "reached " + end.name
             : problem_.parameter_name + " reached " + end.name;
}

bool BranchTracer::approach_excluded_ends(const Node& current, double* h) {
  for (const bool upper : {false, true}) {
    const ParameterEnd& end = upper ? upper_ : lower_;
    if (end.landing || !end.finite()) continue;
    const double gap = std::abs(end.value - current.s());
    const double rate = upper ? current.ds() : -current.ds();  // of approach, per arclength
    if (!(rate > 0.0) || *h * rate <= 0.5 * gap) continue;
    // A target between the point and the end is landed on first, however close to the end.
    const auto& target = options_.target_parameter;
    const bool target_ahead = target && (upper ? *target > current.s() : *target < current.s());
    if (gap <= options_.min_step && !target_ahead) {
      stop(end.reason, "approached " + end.name + " to within min_step " +
                           format(options_.min_step) + ": " + parameter_text(current.s()));
      return false;
    }
    *h = 0.5 * gap / rate;
  }
  return true;
}

void BranchTracer::record(const Node& node) {
  BranchPoint point;
  point.parameter = node.s();
  point.state = node.y.head(n_);
  point.residual = node.residual;
  point.newton_iterations = node.iterations;
  point.step_size = node.step;
  point.tangent = node.tangent;
  point.eigenvalues = node.eigenvalues;
  if (node.counts) point.unstable_count = node.counts->unstable;
  branch_.summary.max_residual = std::max(branch_.summary.max_residual, node.residual);
  branch_.summary.arclength += node.step;
  branch_.points.push_back(std::move(point));
}

void BranchTracer::stop(ContinuationStopReason reason, std::string message) {
  branch_.summary.stop_reason = reason;
  branch_.summary.message = std::move(message);
  stopped_ = true;
}

Branch BranchTracer::run(const Vector& x0, double s0) {
  branch_.parameter_name = problem_.parameter_name;
  branch_.state_names = problem_.state_names;
  if (branch_.state_names.empty()) {
    for (Eigen::Index i = 0; i < n_; ++i) branch_.state_names.push_back("x" + format_number(i));
  }
  auto& summary = branch_.summary;
  summary.corrector = corrector_.name();

  // The start, corrected at s = s0.
  Vector y0(n_ + 1);
  y0 << x0, s0;
  {
    CorrectionResult correction = correct(y0, parameter_constraint(y0));
    Trial trial;
    if (correction.converged()) {
      correction.solution(n_) = s0;
      const detail::Evaluation e = detail::evaluate(problem_, correction.solution, true);
      if (e.ok && detail::max_abs(e.residual) <= options_.corrector.residual_tolerance) {
        const double direction =
            options_.target_parameter
                ? (*options_.target_parameter > s0 ? 1.0 : -1.0)
                : (options_.direction == ContinuationDirection::kIncreasingParameter ? 1.0 : -1.0);
        start_.y = correction.solution;
        start_.tangent = detail::initial_tangent(e.jacobian, direction);
        start_.iterations = correction.iterations;
        start_.residual = detail::max_abs(e.residual);
        if (!start_.tangent.allFinite()) {
          trial.failure = "the tangent at the start is not finite";
        } else if (!add_stability(start_)) {
          trial.failure = "the stability callback returned a non-finite eigenvalue";
        } else {
          trial.node = start_;
        }
      } else {
        trial.failure = e.ok ? "the residual at " + parameter_text(s0) + " exactly is " +
                                   format(detail::max_abs(e.residual))
                             : e.failure;
      }
    } else {
      trial.failure = correction.message;
    }
    if (!trial.node) {
      stop(
          ContinuationStopReason::kCorrectorFailed,
          "the start point at " + parameter_text(s0) + " could not be corrected: " + trial.failure);
      return std::move(branch_);
    }
    record(start_);
  }

  Node current = start_;
  double h = options_.initial_step;
  while (!stopped_) {
    throw_if_cancelled();
    if (summary.steps >= options_.max_steps) {
      stop(ContinuationStopReason::kMaxSteps, "max_steps (" + format_number(options_.max_steps) +
                                                  ") reached at " + parameter_text(current.s()));
      break;
    }
    if (!approach_excluded_ends(current, &h)) break;
    // Predict and correct; a failure halves the step.
    std::string failure;
    Trial trial = at_arclength(current, h);
    if (trial.node) {
      const double cos_angle = current.tangent.dot(trial.node->tangent);
      if (cos_angle < std::cos(options_.max_tangent_angle)) {
        failure = "the tangent turned by " + format(std::acos(std::clamp(cos_angle, -1.0, 1.0))) +
                  " rad > max_tangent_angle";
        trial.node.reset();
      }
    } else {
      failure = trial.failure;
    }
    // A predictor beyond a parameter bound may not be evaluable at all (a model rejects the
    // parameter value, e.g. a negative drag coefficient), which halving alone would only
    // approach: then solve on the bound itself, between the point and the predictor.
    const ParameterEnd* reached_end = nullptr;
    if (!trial.node) {
      const double s_predicted = current.s() + h * current.ds();
      const ParameterEnd* end = lower_.landing && beyond(lower_, false, s_predicted)  ? &lower_
                                : upper_.landing && beyond(upper_, true, s_predicted) ? &upper_
                                                                                      : nullptr;
      if (end != nullptr && end->value != current.s()) {
        Node predicted = current;
        predicted.y = current.y + h * current.tangent;
        Trial last = at_parameter(current, predicted, end->value);
        if (last.node) {
          trial = std::move(last);
          reached_end = end;
        } else {
          failure += "; the natural-parameter solve on the bound failed too: " + last.failure;
        }
      }
    }

    // Does the step end early: on the target, on a bound, or back at the start?
    // (A flag beside the reason rather than std::optional: GCC 12 misreads the latter as
    // maybe-uninitialized.)
    bool ends = false;
    ContinuationStopReason end_reason = ContinuationStopReason::kMaxSteps;
    std::string end_message;
    if (reached_end != nullptr) {
      ends = true;
      if (options_.target_parameter == reached_end->value) {
        end_reason = ContinuationStopReason::kTargetReached;
        end_message = "reached " + parameter_text(reached_end->value);
      } else {
        end_reason = reached_end->reason;
        end_message = reached(*reached_end);
      }
    } else if (trial.node) {
      const double s_from = current.s();
      const double s_to = trial.node->s();
      double first_alpha = 2.0;
      double end_value = 0.0;
      auto consider = [&](double value, ContinuationStopReason reason, std::string message) {
        if (s_to == s_from) return;
        const double alpha = (value - s_from) / (s_to - s_from);
        if (alpha < first_alpha) {
          first_alpha = alpha;
          end_value = value;
          end_reason = reason;
          ends = true;
          end_message = std::move(message);
        }
      };
      const auto& target = options_.target_parameter;
      if (target && s_from != *target && (s_from - *target) * (s_to - *target) <= 0.0) {
        consider(*target, ContinuationStopReason::kTargetReached,
                 "reached " + parameter_text(*target));
      }
      for (const bool upper : {false, true}) {
        const ParameterEnd& end = upper ? upper_ : lower_;
        if (end.landing && beyond(end, upper, s_to)) consider(end.value, end.reason, reached(end));
      }
      const bool outside = (!lower_.landing && beyond(lower_, false, s_to)) ||
                           (!upper_.landing && beyond(upper_, true, s_to));
      if (ends) {
        Trial last = at_parameter(current, *trial.node, end_value);
        if (last.node) {
          trial = std::move(last);
        } else {
          failure = "the natural-parameter solve at " + parameter_text(end_value) +
                    " failed: " + last.failure;
          trial.node.reset();
          ends = false;
        }
      } else if (outside) {
        // The corrector moved the point past an excluded end that the predictor stayed short of.
        failure = "the corrected point at " + parameter_text(s_to) + " lies outside the range " +
                  options_.parameter_range.text();
        trial.node.reset();
      } else if (options_.detect_closure && summary.steps >= 2) {
        if (std::optional<Node> closed = closure(current, *trial.node)) {
          end_reason = ContinuationStopReason::kClosedLoop;
          ends = true;
          end_message = "returned to the start point (distance " +
                        format((closed->y - start_.y).norm()) + ") after arclength " +
                        format(summary.arclength + closed->step);
          trial.node = std::move(closed);
        }
      }
    }

    if (!trial.node) {
      ++summary.rejected_steps;
      h *= options_.step_shrink;
      if (h < options_.min_step) {
        stop(ContinuationStopReason::kStepSizeBelowMinimum,
             "step " + format(h) + " < min_step " + format(options_.min_step) + " at " +
                 parameter_text(current.s()) + "; last failure: " + failure);
      }
      continue;
    }

    // Accept: special points between the two points first (at most a fold and a
    // stability change), in the order met.
    const Node& next = *trial.node;
    std::vector<Located> found;
    if (options_.detect_folds && current.ds() != 0.0 && current.ds() * next.ds() <= 0.0) {
      locate_fold(current, next, &found);
    }
    if (options_.detect_stability_changes && current.counts && next.counts &&
        current.counts->unstable != next.counts->unstable) {
      locate_stability_change(current, next, &found);
    }
    if (found.size() == 2 && comes_before(found[1], found[0])) std::swap(found[0], found[1]);
    for (Located& entry : found) branch_.special_points.push_back(std::move(entry.point));

    record(next);
    ++summary.steps;
    if (options_.progress) options_.progress(summary.steps, options_.max_steps);
    const int iterations = next.iterations;
    current = next;
    if (ends) {
      stop(end_reason, end_message);
      break;
    }
    if (iterations <= options_.fast_iterations) {
      h = std::min(h * options_.step_growth, options_.max_step);
    }
  }
  summary.final_step_size = h;
  summary.special_points = static_cast<int>(branch_.special_points.size());
  return std::move(branch_);
}

void check(bool valid, const std::string& what) {
  if (!valid) throw std::invalid_argument("continue_branch: " + what);
}

}  // namespace

bool ContinuationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (target_parameter && !std::isfinite(*target_parameter)) {
    return fail("target_parameter (" + format(*target_parameter) + ") must be finite");
  }
  if (!(parameter_min < parameter_max)) {
    return fail("parameter_min (" + format(parameter_min) + ") must be < parameter_max (" +
                format(parameter_max) + ")");
  }
  const ParameterRange& range = parameter_range;
  if ((range.lower && !std::isfinite(*range.lower)) ||
      (range.upper && !std::isfinite(*range.upper)) ||
      (range.lower && range.upper && !(*range.lower < *range.upper))) {
    return fail("parameter_range (" + range.text() +
                ") must have finite ends, the lower below the upper");
  }
  if (target_parameter && !range.contains(*target_parameter)) {
    return fail("target_parameter (" + format(*target_parameter) +
                ") lies outside parameter_range (" + range.text() + ")");
  }
  if (!positive(min_step)) return fail("min_step (" + format(min_step) + ") must be > 0");
  if (!positive(max_step)) return fail("max_step (" + format(max_step) + ") must be > 0");
  if (min_step > max_step) {
    return fail("min_step (" + format(min_step) + ") must not exceed max_step (" +
                format(max_step) + ")");
  }
  if (!(initial_step >= min_step && initial_step <= max_step)) {
    return fail("initial_step (" + format(initial_step) + ") must lie in [min_step, max_step] = [" +
                format(min_step) + ", " + format(max_step) + "]");
  }
  if (!(step_growth >= 1.0) || !std::isfinite(step_growth)) {
    return fail("step_growth (" + format(step_growth) + ") must be >= 1");
  }
  if (!(step_shrink > 0.0 && step_shrink < 1.0)) {
    return fail("step_shrink (" + format(step_shrink) + ") must lie in (0, 1)");
  }
  if (fast_iterations < 0) {
    return fail("fast_iterations (" + format_number(fast_iterations) + ") must be >= 0");
  }
  if (!(max_tangent_angle > 0.0 && max_tangent_angle <= std::numbers::pi)) {
    return fail("max_tangent_angle (" + format(max_tangent_angle) + ") must lie in (0, pi]");
  }
  if (max_steps < 1 || max_steps > kMaxStepsLimit) {
    return fail("max_steps (" + format_number(max_steps) + ") must lie in [1, " +
                format_number(kMaxStepsLimit) + "]");
  }
  if (!positive(location_tolerance)) {
    return fail("location_tolerance (" + format(location_tolerance) + ") must be > 0");
  }
  if (max_location_iterations < 1 || max_location_iterations > kMaxLocationIterationsLimit) {
    return fail("max_location_iterations (" + format_number(max_location_iterations) +
                ") must lie in [1, " + format_number(kMaxLocationIterationsLimit) + "]");
  }
  if (!(stability_tolerance >= 0.0) || !std::isfinite(stability_tolerance)) {
    return fail("stability_tolerance (" + format(stability_tolerance) + ") must be >= 0");
  }
  if (!positive(closure_tolerance)) {
    return fail("closure_tolerance (" + format(closure_tolerance) + ") must be > 0");
  }
  return corrector.IsValid(error);
}

double step_resolution(const Eigen::VectorXd& x0, double s0) {
  return 16.0 * std::numeric_limits<double>::epsilon() * std::hypot(x0.norm(), s0);
}

Branch continue_branch(const ContinuationProblem& problem, const Eigen::VectorXd& x0, double s0,
                       const ContinuationOptions& options) {
  return continue_branch(problem, x0, s0, options, NewtonCorrector());
}

Branch continue_branch(const ContinuationProblem& problem, const Eigen::VectorXd& x0, double s0,
                       const ContinuationOptions& options, const Corrector& corrector) {
  const auto start_time = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error))
    throw std::invalid_argument("continue_branch: invalid options: " + error);
  if (!problem.IsValid(&error))
    throw std::invalid_argument("continue_branch: invalid problem: " + error);
  check(x0.size() >= 1, "the start state x0 is empty");
  check(x0.allFinite(), "the start state x0 has a non-finite component");
  check(std::isfinite(s0), "the start parameter s0 (" + format(s0) + ") is not finite");
  check(problem.state_names.empty() ||
            problem.state_names.size() == static_cast<std::size_t>(x0.size()),
        format_number(problem.state_names.size()) + " state names for a state of size " +
            format_number(x0.size()));
  check(s0 >= options.parameter_min && s0 <= options.parameter_max,
        "the start parameter s0 (" + format(s0) +
            ") lies outside [parameter_min, parameter_max] = [" + format(options.parameter_min) +
            ", " + format(options.parameter_max) + "]");
  check(options.parameter_range.contains(s0), "the start parameter s0 (" + format(s0) +
                                                  ") lies outside parameter_range (" +
                                                  options.parameter_range.text() + ")");
  const double resolution = step_resolution(x0, s0);
  check(options.min_step >= resolution, "min_step (" + format(options.min_step) +
                                            ") is below the resolution " + format(resolution) +
                                            " of the start point (16 eps |(x0, s0)|)");
  check(!options.target_parameter || *options.target_parameter != s0,
        "target_parameter (" + format(options.target_parameter.value_or(0.0)) +
            ") equals the start parameter s0: there is nothing to continue");

  BranchTracer tracer(problem, options, corrector, x0.size());
  Branch branch = tracer.run(x0, s0);
  branch.summary.wall_time_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return branch;
}

}  // namespace escape
