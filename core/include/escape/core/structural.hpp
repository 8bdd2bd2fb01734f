#pragma once
// autodiff::Structural: a scalar that is either a known constant or a value that depends on
// the state. Evaluating a model's generalized force Q(q, p) once with the state seeded as
// unknowns tells whether Q is identically zero for the model's parameters (e.g. -c p with
// c = 0), whatever the state: then the model is conservative. Nothing is sampled, so the
// answer cannot be wrong by luck; where it cannot be decided (a branch on the state, a
// function of an unknown that may vanish), the force counts as present. It has every function
// of elementary_functions.hpp.

#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <stdexcept>

namespace escape::autodiff {

// A comparison of a state-dependent Structural value: the code branches on the state.
class UndecidableComparison : public std::logic_error {
 public:
  UndecidableComparison() : std::logic_error("comparison of a state-dependent value") {}
};

class Structural {
 public:
  Structural() = default;
  Structural(double value) : value_(value) {}  // NOLINT(google-explicit-constructor): a constant

  static Structural unknown() {
    Structural s;
    s.constant_ = false;
    return s;
  }

  bool is_constant() const { return constant_; }
  bool is_zero() const { return constant_ && value_ == 0.0; }
  double value() const { return value_; }  // meaningful when is_constant()

  friend Structural operator+(const Structural& a, const Structural& b) {
    if (a.constant_ && b.constant_) return a.value_ + b.value_;
    if (a.is_zero()) return b;
    if (b.is_zero()) return a;
    return unknown();
  }
  friend Structural operator-(const Structural& a) {
    return a.constant_ ? Structural(-a.value_) : unknown();
  }
  friend Structural operator+(const Structural& a) { return a; }
  friend Structural operator-(const Structural& a, const Structural& b) { return a + (-b); }
  friend Structural operator*(const Structural& a, const Structural& b) {
    if (a.constant_ && b.constant_) return a.value_ * b.value_;
    if (a.is_zero() || b.is_zero()) return 0.0;
    return unknown();
  }
  friend Structural operator/(const Structural& a, const Structural& b) {
    if (a.constant_ && b.constant_) return a.value_ / b.value_;
    if (a.is_zero() && !b.constant_) return 0.0;
    return unknown();
  }

  Structural& operator+=(const Structural& b) { return *this = *this + b; }
  Structural& operator-=(const Structural& b) { return *this = *this - b; }
  Structural& operator*=(const Structural& b) { return *this = *this * b; }
  Structural& operator/=(const Structural& b) { return *this = *this / b; }

  friend bool operator<(const Structural& a, const Structural& b) {
    return decided(a, b).value_ < b.value_;
  }
  friend bool operator>(const Structural& a, const Structural& b) {
    return decided(a, b).value_ > b.value_;
  }
  friend bool operator<=(const Structural& a, const Structural& b) {
    return decided(a, b).value_ <= b.value_;
  }
  friend bool operator>=(const Structural& a, const Structural& b) {
    return decided(a, b).value_ >= b.value_;
  }
  friend bool operator==(const Structural& a, const Structural& b) {
    return decided(a, b).value_ == b.value_;
  }
  friend bool operator!=(const Structural& a, const Structural& b) {
    return decided(a, b).value_ != b.value_;
  }

  // f(a): f(value) for a constant, unknown otherwise (f(0) may not be 0).
  template <class F>
  static Structural apply(const Structural& a, F f) {
    return a.constant_ ? Structural(f(a.value_)) : unknown();
  }

 private:
  static const Structural& decided(const Structural& a, const Structural& b) {
    if (!a.constant_ || !b.constant_) throw UndecidableComparison();
    return a;
  }

  double value_ = 0.0;
  bool constant_ = true;
};

inline Structural sqrt(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::sqrt(x); });
}
inline Structural exp(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::exp(x); });
}
inline Structural log(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::log(x); });
}
inline Structural sin(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::sin(x); });
}
inline Structural cos(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::cos(x); });
}
inline Structural tan(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::tan(x); });
}
inline Structural tanh(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::tanh(x); });
}
inline Structural abs(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::abs(x); });
}
inline Structural pow(const Structural& a, double y) {
  return Structural::apply(a, [y](double x) { return std::pow(x, y); });
}
inline Structural atan2(const Structural& y, const Structural& x) {
  if (y.is_constant() && x.is_constant()) return std::atan2(y.value(), x.value());
  return Structural::unknown();
}
inline Structural cbrt(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::cbrt(x); });
}
inline Structural asin(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::asin(x); });
}
inline Structural acos(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::acos(x); });
}
inline Structural atan(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::atan(x); });
}
inline Structural sinh(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::sinh(x); });
}
inline Structural cosh(const Structural& a) {
  return Structural::apply(a, [](double x) { return std::cosh(x); });
}
template <std::integral Integer>
Structural pow(const Structural& a, Integer n) {
  return Structural::apply(a, [n](double x) { return std::pow(x, n); });
}
inline Structural hypot(const Structural& x, const Structural& y) {
  if (x.is_constant() && y.is_constant()) return std::hypot(x.value(), y.value());
  return Structural::unknown();
}

}  // namespace escape::autodiff

namespace Eigen {

template <>
struct NumTraits<escape::autodiff::Structural> : NumTraits<double> {
  using Real = escape::autodiff::Structural;
  using NonInteger = escape::autodiff::Structural;
  using Nested = escape::autodiff::Structural;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1,
  };
};

template <class BinaryOp>
struct ScalarBinaryOpTraits<escape::autodiff::Structural, double, BinaryOp> {
  using ReturnType = escape::autodiff::Structural;
};
template <class BinaryOp>
struct ScalarBinaryOpTraits<double, escape::autodiff::Structural, BinaryOp> {
  using ReturnType = escape::autodiff::Structural;
};

}  // namespace Eigen
