#pragma once
// The elementary functions a model's templates may call, for every scalar the library
// evaluates them with: double, the dual numbers (autodiff.hpp), the second-order Jet
// (jet.hpp), the recording scalars of the vector-field tape (vector_field_tape.hpp) and,
// for Q, autodiff::Structural (structural.hpp):
//
//   sqrt  cbrt  exp  log  pow(x, double)  pow(x, int)
//   sin   cos   tan  asin  acos  atan  atan2(y, x)
//   sinh  cosh  tanh  abs  hypot(x, y)
//
// Call them unqualified after the using-declarations of std's (`using std::sqrt;`): double
// takes std's, the other scalars theirs by argument-dependent lookup. The arguments of
// atan2 and hypot may mix the scalar and double; pow's exponent is a constant (double or
// int). Where a function is not differentiable the library's derivatives are:
//   - abs at 0: 0, the mean of the one-sided derivatives (so x |x| keeps its exact
//     derivative 0 there);
//   - sqrt and cbrt at 0, asin and acos at +-1, pow(x, y) at 0 for y < 1 (second
//     derivatives: y < 2) not an integer: infinite;
//   - atan2(0, 0) and hypot(0, 0): NaN.
// A non-finite derivative is what the library reports as a model that is not
// differentiable at a state (model_evaluation.hpp).
//
// Here: the first derivative phi'(v) of each function, in the scalar S of v (double, a dual
// number, a tape value). Every scalar takes its first derivatives from these formulas, which
// are Eigen's where Eigen's AutoDiffScalar has the function, so that the gradients of the
// dual numbers and of the Jet agree bit for bit.

#include <cmath>
#include <optional>

namespace escape::autodiff::derivative {

// An exponent that is an integer (of moderate size): pow(x, 3.0) is pow(x, 3), whose
// derivatives are exact at x = 0 (n x^(n-1) with x^0 = 1) and which the tape records as
// products.
inline std::optional<int> integer_exponent(double y) {
  if (std::trunc(y) == y && std::abs(y) <= 1 << 20) return static_cast<int>(y);
  return std::nullopt;
}

template <class S>
S tan(const S& v) {
  using std::cos;
  const S c = cos(v);
  return S(1.0) / (c * c);
}
template <class S>
S asin(const S& v) {
  using std::sqrt;
  return S(1.0) / sqrt(S(1.0) - v * v);
}
template <class S>
S acos(const S& v) {
  using std::sqrt;
  return S(-1.0) / sqrt(S(1.0) - v * v);
}
template <class S>
S atan(const S& v) {
  return S(1.0) / (S(1.0) + v * v);
}
template <class S>
S sinh(const S& v) {
  using std::cosh;
  return cosh(v);
}
template <class S>
S cosh(const S& v) {
  using std::sinh;
  return sinh(v);
}
template <class S>
S tanh(const S& v) {
  using std::cosh;
  const S c = cosh(v);
  return S(1.0) / (c * c);
}
// From the value c = cbrt(v).
template <class S>
S cbrt_from_value(const S& c) {
  return S(1.0) / (3.0 * (c * c));
}
// -1, 0 or 1 (0 at 0: see above; and for NaN, whose value is NaN already).
template <class S>
double abs(const S& v) {
  return v < S(0.0) ? -1.0 : (v > S(0.0) ? 1.0 : 0.0);
}
template <class S>
S pow(const S& v, int n) {
  using std::pow;
  if (n == 0) return S(0.0);
  if (n == 1) return S(1.0);
  return static_cast<double>(n) * pow(v, n - 1);
}
// A non-integer exponent y.
template <class S>
S pow(const S& v, double y) {
  using std::pow;
  return y * pow(v, y - 1.0);
}

// The partial derivatives (d/dy, d/dx) of atan2(y, x) and (d/dx, d/dy) of hypot(x, y) = h.
template <class S>
struct Partials {
  S first;
  S second;
};
template <class S>
Partials<S> atan2(const S& y, const S& x) {
  const S r2 = y * y + x * x;
  return {x / r2, -y / r2};
}
template <class S>
Partials<S> hypot_from_value(const S& x, const S& y, const S& h) {
  return {x / h, y / h};
}

}  // namespace escape::autodiff::derivative
