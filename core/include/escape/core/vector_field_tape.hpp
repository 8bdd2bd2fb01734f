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
// tape is the vector field near that point.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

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
};

struct TapeNode {
  TapeOp op = TapeOp::kConstant;
  int a = -1, b = -1;
  double constant = 0.0;
  double value = 0.0;  // at the recording point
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
    TapeVar numerator = a;
    if (a.is_constant()) {
      TapeNode n;
      n.op = TapeOp::kConstant;
      n.constant = a.value_;
      n.value = a.value_;
      numerator = push(n);
    }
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

 private:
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
inline TapeVar pow(const TapeVar& a, double y) {
  if (y == 1.0) return a;
  if (y == 2.0) return a * a;
  return TapeVar::function(TapeOp::kPow, a, std::pow(a.value(), y), y);
}
inline TapeVar abs(const TapeVar& a) {
  return a.value() < 0 ? -a : a;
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
inline TapeDual pow(const TapeDual& a, double y) {
  return TapeDual::chain(a, pow(a.value(), y), y * pow(a.value(), y - 1.0));
}
inline TapeDual abs(const TapeDual& a) {
  return a.value() < 0.0 ? -a : a;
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
