#pragma once
// A root of a scalar function in a bracket [a, b] on which it changes sign, by TOMS 748
// (Alefeld, Potra & Shi: cubic and quadratic inverse interpolation safeguarded by bisection,
// Boost's boost::math::tools::toms748_solve). The bracket holds the root at every step.
//
//   RootOptions options;                        // tolerances in x and f, max iterations
//   const RootSummary s = find_root([](double x) { return x * x - 2.0; }, 1.0, 2.0, options);
//   if (s.converged()) use(s.root);             // s.bracket, s.f_root, s.iterations, s.stop
//
// Values the caller gives are checked: invalid options, non-finite or equal ends, and given
// end values that are not finite or do not bracket a root throw std::invalid_argument.
// What the function does is reported in the summary: ends evaluated here that do not
// bracket a root (kNotBracketed), a value that is not finite (kNonFiniteValue; the bracket
// is then the last one that held the sign change). An exception thrown by the function
// passes through.

#include <functional>
#include <limits>
#include <string>

namespace escape {

// The bracket with the function's values at its ends, lower <= upper.
struct RootBracket {
  double lower = 0.0;
  double upper = 0.0;
  double f_lower = 0.0;
  double f_upper = 0.0;

  double width() const { return upper - lower; }
};

struct RootOptions {
  // The smallest relative_tolerance but 0: adjacent doubles are up to eps apart relative to
  // them, so no bracket can be narrower, and Boost's eps_tolerance keeps 4 eps of room.
  static constexpr double kMinRelativeTolerance = 4.0 * std::numeric_limits<double>::epsilon();
  static constexpr int kMaxIterationsLimit = 100000;

  // Converged when upper - lower <= absolute_tolerance + relative_tolerance *
  // min(|lower|, |upper|) (the default is Boost's eps_tolerance for a double), when
  // |f| <= function_tolerance at an evaluated point, or when bracket_converged says so.
  // relative_tolerance is 0 or at least kMinRelativeTolerance.
  double absolute_tolerance = 0.0;
  double relative_tolerance = kMinRelativeTolerance;
  double function_tolerance = 0.0;
  int max_iterations = 100;  // evaluations of f inside the bracket, 1 .. kMaxIterationsLimit
  // Optional further test on the bracket, for criteria a tolerance in x or f cannot state
  // (e.g. the distance between the states that the two ends stand for).
  std::function<bool(const RootBracket&)> bracket_converged;

  bool IsValid(std::string* error) const;
};

enum class RootStop {
  kConverged,       // a tolerance (or bracket_converged) was met
  kMaxIterations,   // max_iterations evaluations without convergence
  kNotBracketed,    // f(a) and f(b), evaluated here, have the same sign: no iteration ran
  kNonFiniteValue,  // f was not finite at an end evaluated here or inside the bracket
};

// "converged", "max iterations", "not bracketed", "non-finite value".
std::string to_string(RootStop stop);

struct RootSummary {
  RootStop stop = RootStop::kNotBracketed;
  double root = 0.0;    // the end of the final bracket with the smaller |f|
  double f_root = 0.0;  // f(root), as evaluated (or given)
  // The final bracket: [x, x] at an exact root x, the last one with a sign change after
  // kNonFiniteValue.
  RootBracket bracket;
  int iterations = 0;   // evaluations of f inside the bracket
  int evaluations = 0;  // all evaluations of f made by find_root (ends included)

  bool converged() const { return stop == RootStop::kConverged; }
};

// Evaluates f at a and b first (two evaluations); a and b in either order.
RootSummary find_root(const std::function<double(double)>& f, double a, double b,
                      const RootOptions& options = {});

// With f(a) and f(b) known (they must be finite and of opposite signs, or one of them zero).
RootSummary find_root(const std::function<double(double)>& f, double a, double b, double f_a,
                      double f_b, const RootOptions& options = {});

}  // namespace escape
