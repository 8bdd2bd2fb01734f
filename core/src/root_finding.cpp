#include "escape/core/root_finding.hpp"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>

#include "escape/core/format.hpp"

namespace escape {
namespace {

// Thrown through Boost's solver when f is not finite, caught in solve(): TOMS 748 has no
// way to stop on a value it cannot use.
struct NonFiniteValue {};

bool same_sign(double f_a, double f_b) {
  return (f_a < 0.0 && f_b < 0.0) || (f_a > 0.0 && f_b > 0.0);
}

// The end with the smaller |f| (a finite one first).
void take_best_end(RootSummary* s) {
  const RootBracket& b = s->bracket;
  const bool upper = !std::isfinite(b.f_lower) || std::abs(b.f_upper) < std::abs(b.f_lower);
  s->root = upper ? b.upper : b.lower;
  s->f_root = upper ? b.f_upper : b.f_lower;
}

RootBracket ordered(double a, double b, double f_a, double f_b) {
  return a < b ? RootBracket{a, b, f_a, f_b} : RootBracket{b, a, f_b, f_a};
}

// TOMS 748 on a bracket whose end values are finite and of opposite signs (or zero).
RootSummary solve(const std::function<double(double)>& f, const RootBracket& start,
                  const RootOptions& options, int evaluations) {
  RootSummary s;
  s.bracket = start;
  s.evaluations = evaluations;
  const double f_tolerance = options.function_tolerance;
  auto small_enough = [&](double width, double lower, double upper) {
    return width <= options.absolute_tolerance +
                        options.relative_tolerance * std::min(std::abs(lower), std::abs(upper));
  };
  auto converged = [&](const RootBracket& b) {
    return std::abs(b.f_lower) <= f_tolerance || std::abs(b.f_upper) <= f_tolerance ||
           small_enough(b.width(), b.lower, b.upper) ||
           (options.bracket_converged && options.bracket_converged(b));
  };
  if (converged(start)) {
    s.stop = RootStop::kConverged;
    if (start.f_lower == 0.0) s.bracket = RootBracket{start.lower, start.lower, 0.0, 0.0};
    if (start.f_upper == 0.0) s.bracket = RootBracket{start.upper, start.upper, 0.0, 0.0};
    take_best_end(&s);
    return s;
  }
  // s.bracket follows Boost's bracket step for step (the same sign rule), with the true
  // values where Boost is told 0 for |f| <= function_tolerance (which stops it).
  auto g = [&](double x) {
    const double fx = f(x);
    ++s.iterations;
    ++s.evaluations;
    if (!std::isfinite(fx)) throw NonFiniteValue{};
    RootBracket& b = s.bracket;
    if (fx == 0.0) {
      b = RootBracket{x, x, 0.0, 0.0};  // an exact root: the bracket collapses onto it
    } else if ((b.f_lower < 0.0) != (fx < 0.0)) {
      b.upper = x;
      b.f_upper = fx;
    } else {
      b.lower = x;
      b.f_lower = fx;
    }
    return std::abs(fx) <= f_tolerance ? 0.0 : fx;
  };
  auto tolerance = [&](double lower, double upper) {
    return small_enough(upper - lower, lower, upper) ||
           (options.bracket_converged && options.bracket_converged(s.bracket));
  };
  std::uintmax_t iterations = static_cast<std::uintmax_t>(options.max_iterations);
  try {
    boost::math::tools::toms748_solve(g, start.lower, start.upper, start.f_lower, start.f_upper,
                                      tolerance, iterations);
    s.stop = converged(s.bracket) ? RootStop::kConverged : RootStop::kMaxIterations;
  } catch (const NonFiniteValue&) {
    s.stop = RootStop::kNonFiniteValue;
  }
  take_best_end(&s);
  return s;
}

void check_arguments(double a, double b, const RootOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("find_root: " + error);
  if (!std::isfinite(a) || !std::isfinite(b) || a == b) {
    throw std::invalid_argument("find_root: the bracket needs finite, distinct ends, got a = " +
                                format_number(a) + ", b = " + format_number(b));
  }
}

}  // namespace

std::string to_string(RootStop stop) {
  switch (stop) {
    case RootStop::kConverged:
      return "converged";
    case RootStop::kMaxIterations:
      return "max iterations";
    case RootStop::kNotBracketed:
      return "not bracketed";
    case RootStop::kNonFiniteValue:
      return "non-finite value";
  }
  return "unknown";
}

bool RootOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  const std::pair<const char*, double> tolerances[] = {{"absolute_tolerance", absolute_tolerance},
                                                       {"relative_tolerance", relative_tolerance},
                                                       {"function_tolerance", function_tolerance}};
  for (const auto& [name, value] : tolerances) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      return fail(std::string(name) + " must be finite and >= 0, got " + format_number(value));
    }
  }
  if (relative_tolerance > 0.0 && relative_tolerance < kMinRelativeTolerance) {
    return fail("relative_tolerance " + format_number(relative_tolerance) +
                " cannot be met in double precision: use 0 or at least " +
                format_number(kMinRelativeTolerance) +
                " (4 eps; adjacent doubles are up to eps apart relative to them)");
  }
  if (max_iterations < 1) {
    return fail("max_iterations must be >= 1, got " + format_number(max_iterations));
  }
  if (max_iterations > kMaxIterationsLimit) {
    return fail("max_iterations must be at most " + format_number(kMaxIterationsLimit) + ", got " +
                format_number(max_iterations));
  }
  return true;
}

RootSummary find_root(const std::function<double(double)>& f, double a, double b,
                      const RootOptions& options) {
  check_arguments(a, b, options);
  const double f_a = f(a);
  const double f_b = f(b);
  if (!std::isfinite(f_a) || !std::isfinite(f_b) || same_sign(f_a, f_b)) {
    RootSummary s;
    s.stop = std::isfinite(f_a) && std::isfinite(f_b) ? RootStop::kNotBracketed
                                                      : RootStop::kNonFiniteValue;
    s.bracket = ordered(a, b, f_a, f_b);
    s.evaluations = 2;
    take_best_end(&s);
    return s;
  }
  return solve(f, ordered(a, b, f_a, f_b), options, 2);
}

RootSummary find_root(const std::function<double(double)>& f, double a, double b, double f_a,
                      double f_b, const RootOptions& options) {
  check_arguments(a, b, options);
  if (!std::isfinite(f_a) || !std::isfinite(f_b)) {
    throw std::invalid_argument("find_root: the values at the ends must be finite, got f(" +
                                format_number(a) + ") = " + format_number(f_a) + ", f(" +
                                format_number(b) + ") = " + format_number(f_b));
  }
  if (same_sign(f_a, f_b)) {
    throw std::invalid_argument("find_root: [" + format_number(a) + ", " + format_number(b) +
                                "] does not bracket a root: f(" + format_number(a) +
                                ") = " + format_number(f_a) + " and f(" + format_number(b) +
                                ") = " + format_number(f_b) + " have the same sign");
  }
  return solve(f, ordered(a, b, f_a, f_b), options, 0);
}

}  // namespace escape
