#pragma once
// A model's vector field f(z) = J grad H(z) + (0, Q(z)) recorded once as a tape of
// elementary operations (a straight-line program from the 4 state variables to the 4
// components of f), so that it can be re-evaluated in other arithmetic: truncated Taylor
// series for the parameterization of invariant manifolds (its TaylorTape, in
// manifolds/src/stable_manifold_parameterization.cpp).
//
// Recording evaluates the model templates with two scalars: TapeVar (a node of the tape,
// or a constant folded at once) for Q, and TapeDual (a TapeVar value with its 4 partial
// derivatives, forward mode) for H, whose gradient is what f needs. Operations on
// constants are folded, multiplications by 0 and 1 and additions of 0 are dropped, and the
// nodes no output depends on are pruned, so the derivatives that vanish identically cost
// nothing. Branches on the state (abs, comparisons) are taken at the recording point: the
// tape is the vector field near that point. Every function of elementary_functions.hpp is
// recorded: tan, sinh, cosh, tanh, cbrt and hypot in terms of the others, integer powers as
// products, atan, asin and acos (and atan2 through atan) as kAntiderivative nodes.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <concepts>
#include <stdexcept>
#include <vector>

#include "escape/core/elementary_functions.hpp"
#include "escape/core/types.hpp"

namespace escape::autodiff {

enum class TapeOp {
  kInput,     // state variable `a`
  kConstant,  // `constant` (only where an operation needs a node: constant / node)
  kAdd,       // a + b
  kSub,       // a - b
  kMul,       // a * b
  kDiv,       // a / b
  kScale,     // constant * a
  kShift,     // a + constant
  kNeg,       // -a
  kSqrt,
  kExp,
  kLog,
  kSin,
  kCos,
  kPow,  // a ^ constant
  // F(a) for a function F whose derivative is 1 / b (b a node): atan (b = 1 + a^2), asin
  // (b = sqrt(1 - a^2)), acos (b = -sqrt(1 - a^2)). `function` is F, for the value at the
  // expansion point; the Taylor coefficients follow from b F(a)' = a' as those of log do.
  kAntiderivative,
};

struct TapeNode {
  TapeOp op = TapeOp::kConstant;
  int a = -1, b = -1;
  double constant = 0.0;
  double value = 0.0;                    // at the recording point
  double (*function)(double) = nullptr;  // kAntiderivative: F
};

// A tape output: a node, or a constant where the output does not depend on the state.
struct TapeTerm {
  int node = -1;
  double constant = 0.0;
};

struct VectorFieldTape {
  std::vector<TapeNode> nodes;  // in evaluation order; operands precede their uses
  std::array<TapeTerm, kStateDimension> outputs{};
  State point = State::Zero();  // where it was recorded
};

namespace tape_detail {
inline thread_local std::vector<TapeNode>* recording = nullptr;
}

// A value being recorded: a tape node, or a constant (node = -1).
class TapeVar {
 public:
  TapeVar() = default;
  TapeVar(double constant) : value_(constant) {}  // NOLINT(google-explicit-constructor)

  static TapeVar input(int index, double value) {
    TapeNode n;
    n.op = TapeOp::kInput;
    n.a = index;
    n.value = value;
    return push(n);
  }

  double value() const { return value_; }
  int node() const { return node_; }
  bool is_constant() const { return node_ < 0; }
  bool is_constant(double c) const { return node_ < 0 && value_ == c; }

  friend TapeVar operator+(const TapeVar& a, const TapeVar& b) {
    if (a.is_constant() && b.is_constant()) return a.value_ + b.value_;
    if (a.is_constant()) return shift(b, a.value_);
    if (b.is_constant()) return shift(a, b.value_);
    return binary(TapeOp::kAdd, a, b, a.value_ + b.value_);
  }
  friend TapeVar operator-(const TapeVar& a, const TapeVar& b) {
    if (a.is_constant() && b.is_constant()) return a.value_ - b.value_;
    if (b.is_constant()) return shift(a, -b.value_);
    if (a.is_constant()) return shift(-b, a.value_);
    return binary(TapeOp::kSub, a, b, a.value_ - b.value_);
  }
  friend TapeVar operator-(const TapeVar& a) {
    if (a.is_constant()) return -a.value_;
    return unary(TapeOp::kNeg, a, 0.0, -a.value_);
  }
  friend TapeVar operator+(const TapeVar& a) { return a; }
  friend TapeVar operator*(const TapeVar& a, const TapeVar& b) {
    if (a.is_constant() && b.is_constant()) return a.value_ * b.value_;
    if (a.is_constant()) return scale(b, a.value_);
    if (b.is_constant()) return scale(a, b.value_);
    return binary(TapeOp::kMul, a, b, a.value_ * b.value_);
  }
  friend TapeVar operator/(const TapeVar& a, const TapeVar& b) {
    if (a.is_constant() && b.is_constant()) return a.value_ / b.value_;
    if (b.is_constant()) return scale(a, 1.0 / b.value_);
    if (a.is_constant(0.0)) return 0.0;
    const TapeVar numerator = a.is_constant() ? constant_node(a.value_) : a;
    return binary(TapeOp::kDiv, numerator, b, a.value_ / b.value_);
  }

  TapeVar& operator+=(const TapeVar& b) { return *this = *this + b; }
  TapeVar& operator-=(const TapeVar& b) { return *this = *this - b; }
  TapeVar& operator*=(const TapeVar& b) { return *this = *this * b; }
  TapeVar& operator/=(const TapeVar& b) { return *this = *this / b; }

  friend bool operator<(const TapeVar& a, const TapeVar& b) { return a.value_ < b.value_; }
  friend bool operator>(const TapeVar& a, const TapeVar& b) { return a.value_ > b.value_; }
  friend bool operator<=(const TapeVar& a, const TapeVar& b) { return a.value_ <= b.value_; }
  friend bool operator>=(const TapeVar& a, const TapeVar& b) { return a.value_ >= b.value_; }
  friend bool operator==(const TapeVar& a, const TapeVar& b) { return a.value_ == b.value_; }
  friend bool operator!=(const TapeVar& a, const TapeVar& b) { return a.value_ != b.value_; }

  // f(a) for an elementary function, `value` = f(a.value()); c its constant argument (pow).
  static TapeVar function(TapeOp op, const TapeVar& a, double value, double c = 0.0) {
    if (a.is_constant()) return value;
    return unary(op, a, c, value);
  }
  // F(a) with F' = 1 / slope_denominator (kAntiderivative).
  static TapeVar antiderivative(double (*f)(double), const TapeVar& a,
                                const TapeVar& slope_denominator) {
    if (a.is_constant()) return f(a.value_);
    TapeNode n;
    n.op = TapeOp::kAntiderivative;
    n.a = a.node_;
    n.value = f(a.value_);
    n.function = f;
    TapeVar b = slope_denominator;
    if (b.is_constant()) b = constant_node(b.value_);
    n.b = b.node_;
    return push(n);
  }

 private:
  static TapeVar constant_node(double c) {
    TapeNode n;
    n.op = TapeOp::kConstant;
    n.constant = c;
    n.value = c;
    return push(n);
  }
  static TapeVar push(const TapeNode& n) {
    if (tape_detail::recording == nullptr) {
      throw std::logic_error("TapeVar: an operation on the state outside a tape recording");
    }
    tape_detail::recording->push_back(n);
    TapeVar r(n.value);
    r.node_ = static_cast<int>(tape_detail::recording->size()) - 1;
    return r;
  }
  static TapeVar binary(TapeOp op, const TapeVar& a, const TapeVar& b, double value) {
    TapeNode n;
    n.op = op;
    n.a = a.node_;
    n.b = b.node_;
    n.value = value;
    return push(n);
  }
  static TapeVar unary(TapeOp op, const TapeVar& a, double c, double value) {
    TapeNode n;
    n.op = op;
    n.a = a.node_;
    n.constant = c;
    n.value = value;
    return push(n);
  }
  static TapeVar scale(const TapeVar& a, double c) {
    if (c == 0.0) return 0.0;
    if (c == 1.0) return a;
    return unary(TapeOp::kScale, a, c, c * a.value_);
  }
  static TapeVar shift(const TapeVar& a, double c) {
    if (c == 0.0) return a;
    return unary(TapeOp::kShift, a, c, a.value_ + c);
  }

  double value_ = 0.0;
  int node_ = -1;
};

inline TapeVar sqrt(const TapeVar& a) {
  return TapeVar::function(TapeOp::kSqrt, a, std::sqrt(a.value()));
}
inline TapeVar exp(const TapeVar& a) {
  return TapeVar::function(TapeOp::kExp, a, std::exp(a.value()));
}
inline TapeVar log(const TapeVar& a) {
  return TapeVar::function(TapeOp::kLog, a, std::log(a.value()));
}
inline TapeVar sin(const TapeVar& a) {
  return TapeVar::function(TapeOp::kSin, a, std::sin(a.value()));
}
inline TapeVar cos(const TapeVar& a) {
  return TapeVar::function(TapeOp::kCos, a, std::cos(a.value()));
}
// a^n as products (exact Taylor coefficients at a = 0, where kPow's recurrence divides by
// a), 1 / a^-n for n < 0.
template <std::integral Integer>
TapeVar pow(const TapeVar& a, Integer integer) {
  int n = static_cast<int>(integer);
  if (n < 0) return 1.0 / pow(a, -n);
  TapeVar result = 1.0, square = a;
  for (; n > 0; n /= 2) {
    if (n % 2 == 1) result *= square;
    if (n > 1) square *= square;
  }
  return result;
}
inline TapeVar pow(const TapeVar& a, double y) {
  if (const auto n = derivative::integer_exponent(y)) return pow(a, *n);
  return TapeVar::function(TapeOp::kPow, a, std::pow(a.value(), y), y);
}
// The branches are taken at the recording point. abs at 0 is recorded as the constant 0,
// with derivative 0 (elementary_functions.hpp).
inline TapeVar abs(const TapeVar& a) {
  if (a.value() < 0.0) return -a;
  if (a.value() > 0.0) return a;
  return a.is_constant() ? a : TapeVar(0.0);
}
inline TapeVar cbrt(const TapeVar& a) {
  if (a.is_constant()) return std::cbrt(a.value());
  return a.value() < 0.0 ? -pow(-a, 1.0 / 3.0) : pow(a, 1.0 / 3.0);
}
inline TapeVar tan(const TapeVar& a) {
  return sin(a) / cos(a);
}
inline TapeVar sinh(const TapeVar& a) {
  const TapeVar e = exp(a);
  return 0.5 * (e - 1.0 / e);
}
inline TapeVar cosh(const TapeVar& a) {
  const TapeVar e = exp(a);
  return 0.5 * (e + 1.0 / e);
}
// (1 - e^-2a) / (1 + e^-2a) with the exponent negative (no overflow).
inline TapeVar tanh(const TapeVar& a) {
  if (a.is_constant()) return std::tanh(a.value());
  if (a.value() >= 0.0) {
    const TapeVar e = exp(-2.0 * a);
    return (1.0 - e) / (1.0 + e);
  }
  const TapeVar e = exp(2.0 * a);
  return (e - 1.0) / (e + 1.0);
}
inline TapeVar atan(const TapeVar& a) {
  return TapeVar::antiderivative([](double x) { return std::atan(x); }, a, 1.0 + a * a);
}
inline TapeVar asin(const TapeVar& a) {
  return TapeVar::antiderivative([](double x) { return std::asin(x); }, a, sqrt(1.0 - a * a));
}
inline TapeVar acos(const TapeVar& a) {
  return TapeVar::antiderivative([](double x) { return std::acos(x); }, a, -sqrt(1.0 - a * a));
}
// atan(y / x) or -atan(x / y), whichever ratio is at most 1 in size at the recording point,
// plus the constant that makes it atan2's branch there.
inline TapeVar atan2(const TapeVar& y, const TapeVar& x) {
  const double value = std::atan2(y.value(), x.value());
  if (y.is_constant() && x.is_constant()) return value;
  if (std::abs(x.value()) >= std::abs(y.value())) {
    const TapeVar base = atan(y / x);
    return base + (value - base.value());
  }
  const TapeVar base = -atan(x / y);
  return base + (value - base.value());
}
inline TapeVar hypot(const TapeVar& x, const TapeVar& y) {
  if (x.is_constant() && y.is_constant()) return std::hypot(x.value(), y.value());
  return sqrt(x * x + y * y);
}

// A recorded value with its partial derivatives in the 4 state variables (forward mode).
class TapeDual {
 public:
  using Partials = std::array<TapeVar, kStateDimension>;

  TapeDual() = default;
  TapeDual(double constant) : value_(constant) {}  // NOLINT(google-explicit-constructor)
  TapeDual(const TapeVar& value, const Partials& partials) : value_(value), d_(partials) {}

  static TapeDual variable(int index, double value) {
    Partials d{};
    d[static_cast<std::size_t>(index)] = 1.0;
    return {TapeVar::input(index, value), d};
  }

  const TapeVar& value() const { return value_; }
  const TapeVar& partial(int i) const { return d_[static_cast<std::size_t>(i)]; }

  friend TapeDual operator+(const TapeDual& a, const TapeDual& b) {
    Partials d;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = a.d_[i] + b.d_[i];
    return {a.value_ + b.value_, d};
  }
  friend TapeDual operator-(const TapeDual& a, const TapeDual& b) {
    Partials d;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = a.d_[i] - b.d_[i];
    return {a.value_ - b.value_, d};
  }
  friend TapeDual operator-(const TapeDual& a) {
    Partials d;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = -a.d_[i];
    return {-a.value_, d};
  }
  friend TapeDual operator+(const TapeDual& a) { return a; }
  friend TapeDual operator*(const TapeDual& a, const TapeDual& b) {
    Partials d;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = a.d_[i] * b.value_ + a.value_ * b.d_[i];
    return {a.value_ * b.value_, d};
  }
  friend TapeDual operator/(const TapeDual& a, const TapeDual& b) {
    const TapeVar v = a.value_ / b.value_;
    Partials d;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = (a.d_[i] - v * b.d_[i]) / b.value_;
    return {v, d};
  }

  TapeDual& operator+=(const TapeDual& b) { return *this = *this + b; }
  TapeDual& operator-=(const TapeDual& b) { return *this = *this - b; }
  TapeDual& operator*=(const TapeDual& b) { return *this = *this * b; }
  TapeDual& operator/=(const TapeDual& b) { return *this = *this / b; }

  friend bool operator<(const TapeDual& a, const TapeDual& b) { return a.value_ < b.value_; }
  friend bool operator>(const TapeDual& a, const TapeDual& b) { return a.value_ > b.value_; }
  friend bool operator<=(const TapeDual& a, const TapeDual& b) { return a.value_ <= b.value_; }
  friend bool operator>=(const TapeDual& a, const TapeDual& b) { return a.value_ >= b.value_; }
  friend bool operator==(const TapeDual& a, const TapeDual& b) { return a.value_ == b.value_; }
  friend bool operator!=(const TapeDual& a, const TapeDual& b) { return a.value_ != b.value_; }

  // phi(a) with phi(a) = value and phi'(a) = first (both recorded).
  static TapeDual chain(const TapeDual& a, const TapeVar& value, const TapeVar& first) {
    Partials d;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = a.d_[i] * first;
    return {value, d};
  }
  // phi(a, b) with its partial derivatives.
  static TapeDual chain(const TapeDual& a, const TapeDual& b, const TapeVar& value,
                        const TapeVar& first_a, const TapeVar& first_b) {
    Partials d;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = a.d_[i] * first_a + b.d_[i] * first_b;
    return {value, d};
  }

 private:
  TapeVar value_;
  Partials d_{};
};

inline TapeDual sqrt(const TapeDual& a) {
  const TapeVar s = sqrt(a.value());
  return TapeDual::chain(a, s, 0.5 / s);
}
inline TapeDual exp(const TapeDual& a) {
  const TapeVar e = exp(a.value());
  return TapeDual::chain(a, e, e);
}
inline TapeDual log(const TapeDual& a) {
  return TapeDual::chain(a, log(a.value()), 1.0 / a.value());
}
inline TapeDual sin(const TapeDual& a) {
  return TapeDual::chain(a, sin(a.value()), cos(a.value()));
}
inline TapeDual cos(const TapeDual& a) {
  return TapeDual::chain(a, cos(a.value()), -sin(a.value()));
}
template <std::integral Integer>
TapeDual pow(const TapeDual& a, Integer integer) {
  const int n = static_cast<int>(integer);
  if (n == 0) return 1.0;
  if (n == 1) return a;
  return TapeDual::chain(a, pow(a.value(), n), derivative::pow(a.value(), n));
}
inline TapeDual pow(const TapeDual& a, double y) {
  if (const auto n = derivative::integer_exponent(y)) return pow(a, *n);
  return TapeDual::chain(a, pow(a.value(), y), derivative::pow(a.value(), y));
}
inline TapeDual abs(const TapeDual& a) {
  return TapeDual::chain(a, abs(a.value()), derivative::abs(a.value().value()));
}
inline TapeDual cbrt(const TapeDual& a) {
  const TapeVar c = cbrt(a.value());
  return TapeDual::chain(a, c, derivative::cbrt_from_value(c));
}
inline TapeDual tan(const TapeDual& a) {
  return TapeDual::chain(a, tan(a.value()), derivative::tan(a.value()));
}
inline TapeDual asin(const TapeDual& a) {
  return TapeDual::chain(a, asin(a.value()), derivative::asin(a.value()));
}
inline TapeDual acos(const TapeDual& a) {
  return TapeDual::chain(a, acos(a.value()), derivative::acos(a.value()));
}
inline TapeDual atan(const TapeDual& a) {
  return TapeDual::chain(a, atan(a.value()), derivative::atan(a.value()));
}
inline TapeDual sinh(const TapeDual& a) {
  return TapeDual::chain(a, sinh(a.value()), derivative::sinh(a.value()));
}
inline TapeDual cosh(const TapeDual& a) {
  return TapeDual::chain(a, cosh(a.value()), derivative::cosh(a.value()));
}
inline TapeDual tanh(const TapeDual& a) {
  return TapeDual::chain(a, tanh(a.value()), derivative::tanh(a.value()));
}
inline TapeDual atan2(const TapeDual& y, const TapeDual& x) {
  const auto first = derivative::atan2(y.value(), x.value());
  return TapeDual::chain(y, x, atan2(y.value(), x.value()), first.first, first.second);
}
inline TapeDual hypot(const TapeDual& x, const TapeDual& y) {
  const TapeVar h = hypot(x.value(), y.value());
  const auto first = derivative::hypot_from_value(x.value(), y.value(), h);
  return TapeDual::chain(x, y, h, first.first, first.second);
}

// Drops the nodes no output depends on and renumbers the rest.
inline void prune(VectorFieldTape& tape) {
  std::vector<char> used(tape.nodes.size(), 0);
  for (const TapeTerm& t : tape.outputs) {
    if (t.node >= 0) used[static_cast<std::size_t>(t.node)] = 1;
  }
  for (std::size_t k = tape.nodes.size(); k-- > 0;) {
    if (!used[k]) continue;
    const TapeNode& n = tape.nodes[k];
    if (n.op == TapeOp::kInput || n.op == TapeOp::kConstant) continue;
    if (n.a >= 0) used[static_cast<std::size_t>(n.a)] = 1;
    if (n.b >= 0) used[static_cast<std::size_t>(n.b)] = 1;
  }
  std::vector<int> renumber(tape.nodes.size(), -1);
  std::vector<TapeNode> kept;
  for (std::size_t k = 0; k < tape.nodes.size(); ++k) {
    if (!used[k]) continue;
    TapeNode n = tape.nodes[k];
    if (n.op != TapeOp::kInput && n.op != TapeOp::kConstant) {
      if (n.a >= 0) n.a = renumber[static_cast<std::size_t>(n.a)];
      if (n.b >= 0) n.b = renumber[static_cast<std::size_t>(n.b)];
    }
    renumber[k] = static_cast<int>(kept.size());
    kept.push_back(n);
  }
  for (TapeTerm& t : tape.outputs) {
    if (t.node >= 0) t.node = renumber[static_cast<std::size_t>(t.node)];
  }
  tape.nodes = std::move(kept);
}

}  // namespace escape::autodiff

namespace Eigen {

namespace escape_tape {
// The traits of a recording scalar built on double.
template <class S, int Read, int Add, int Mul>
struct ScalarTraits : NumTraits<double> {
  using Real = S;
  using NonInteger = S;
  using Nested = S;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = Read,
    AddCost = Add,
    MulCost = Mul,
  };
};
template <class S>
struct WithDouble {
  using ReturnType = S;
};
}  // namespace escape_tape

template <>
struct NumTraits<escape::autodiff::TapeVar>
    : escape_tape::ScalarTraits<escape::autodiff::TapeVar, 1, 5, 5> {};
template <>
struct NumTraits<escape::autodiff::TapeDual>
    : escape_tape::ScalarTraits<escape::autodiff::TapeDual, 5, 25, 50> {};
template <class BinaryOp>
struct ScalarBinaryOpTraits<escape::autodiff::TapeVar, double, BinaryOp>
    : escape_tape::WithDouble<escape::autodiff::TapeVar> {};
template <class BinaryOp>
struct ScalarBinaryOpTraits<double, escape::autodiff::TapeVar, BinaryOp>
    : escape_tape::WithDouble<escape::autodiff::TapeVar> {};
template <class BinaryOp>
struct ScalarBinaryOpTraits<escape::autodiff::TapeDual, double, BinaryOp>
    : escape_tape::WithDouble<escape::autodiff::TapeDual> {};
template <class BinaryOp>
struct ScalarBinaryOpTraits<double, escape::autodiff::TapeDual, BinaryOp>
    : escape_tape::WithDouble<escape::autodiff::TapeDual> {};

}  // namespace Eigen

namespace escape::autodiff {

// Records f = (dH/dp, -dH/dq + Q) at z. `hamiltonian(StateT<TapeDual>)` and
// `force(StateT<TapeVar>)` (returning a 2-vector; ignored if `with_force` is false) are the
// model's templates.
template <class Hamiltonian, class Force>
VectorFieldTape record_vector_field(const State& z, const Hamiltonian& hamiltonian,
                                    const Force& force, bool with_force) {
  VectorFieldTape tape;
  tape.point = z;
  std::vector<TapeNode>* previous = tape_detail::recording;
  tape_detail::recording = &tape.nodes;
  try {
    StateT<TapeDual> x;
    for (int i = 0; i < kStateDimension; ++i) x[i] = TapeDual::variable(i, z[i]);
    const TapeDual h = hamiltonian(x);
    std::array<TapeVar, kStateDimension> f = {h.partial(2), h.partial(3), -h.partial(0),
                                              -h.partial(1)};
    if (with_force) {
      StateT<TapeVar> y;
      for (int i = 0; i < kStateDimension; ++i) y[i] = x[i].value();
      const Vector2T<TapeVar> q = force(y);
      f[2] += q[0];
      f[3] += q[1];
    }
    for (int i = 0; i < kStateDimension; ++i) {
      tape.outputs[static_cast<std::size_t>(i)] = {f[static_cast<std::size_t>(i)].node(),
                                                   f[static_cast<std::size_t>(i)].value()};
    }
  } catch (...) {
    tape_detail::recording = previous;
    throw;
  }
  tape_detail::recording = previous;
  prune(tape);
  return tape;
}

}  // namespace escape::autodiff
