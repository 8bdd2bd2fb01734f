#pragma once
// autodiff::Jet: a second-order forward-mode scalar in the 4 state variables, carrying a
// value, its gradient and its (symmetric) Hessian. One evaluation of a model template with
// Jet gives H, grad H and Hess H together: what the variational equations need at every
// right-hand side. It replaces nesting Eigen's AutoDiffScalar (Dual2) there, whose 4 x 5
// dual components and expression templates cost several times more
// (tests/benchmarks/boundary_benchmark: the stable-manifold boundaries ~2.5x faster).
//
// The value and the gradient are computed with exactly the formulas of Eigen's
// AutoDiffScalar (same operations in the same order), so the gradient agrees bit for bit
// with autodiff::gradient; the Hessian follows from the second-order chain rule
// (a b)'' = a'' b + a b'' + a' b'^T + b' a'^T, (phi(a))'' = phi'(a) a'' + phi''(a) a' a'^T.

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "escape/core/types.hpp"

namespace escape::autodiff {

class Jet {
 public:
  static constexpr int kVariables = kStateDimension;
  // The upper triangle of the Hessian, row by row: (0,0) (0,1) .. (0,3) (1,1) .. (3,3).
  static constexpr int kHessianEntries = kVariables * (kVariables + 1) / 2;

  Jet() = default;
  Jet(double value) : value_(value) {}  // NOLINT(google-explicit-constructor): a constant

  // The independent variable `index` at `value`.
  static Jet variable(double value, int index) {
    Jet x(value);
    x.gradient_[static_cast<std::size_t>(index)] = 1.0;
    return x;
  }

  double value() const { return value_; }
  const std::array<double, kVariables>& gradient() const { return gradient_; }
  double hessian(int i, int j) const { return hessian_[index(i, j)]; }

  static constexpr std::size_t index(int i, int j) {
    if (i > j) return index(j, i);
    return static_cast<std::size_t>(i * kVariables - i * (i - 1) / 2 + (j - i));
  }

  friend Jet operator+(const Jet& a, const Jet& b) {
    Jet r(a.value_ + b.value_);
    for (int i = 0; i < kVariables; ++i) r.g(i) = a.g(i) + b.g(i);
    for (int k = 0; k < kHessianEntries; ++k) r.h(k) = a.h(k) + b.h(k);
    return r;
  }
  friend Jet operator-(const Jet& a, const Jet& b) {
    Jet r(a.value_ - b.value_);
    for (int i = 0; i < kVariables; ++i) r.g(i) = a.g(i) - b.g(i);
    for (int k = 0; k < kHessianEntries; ++k) r.h(k) = a.h(k) - b.h(k);
    return r;
  }
  friend Jet operator-(const Jet& a) {
    Jet r(-a.value_);
    for (int i = 0; i < kVariables; ++i) r.g(i) = -a.g(i);
    for (int k = 0; k < kHessianEntries; ++k) r.h(k) = -a.h(k);
    return r;
  }
  friend Jet operator+(const Jet& a) { return a; }
  friend Jet operator+(const Jet& a, double b) {
    Jet r = a;
    r.value_ += b;
    return r;
  }
  friend Jet operator+(double a, const Jet& b) { return b + a; }
  friend Jet operator-(const Jet& a, double b) {
    Jet r = a;
    r.value_ -= b;
    return r;
  }
  friend Jet operator-(double a, const Jet& b) {
    Jet r = -b;
    r.value_ = a - b.value_;
    return r;
  }

  friend Jet operator*(const Jet& a, const Jet& b) {
    Jet r(a.value_ * b.value_);
    for (int i = 0; i < kVariables; ++i) r.g(i) = a.g(i) * b.value_ + b.g(i) * a.value_;
    int k = 0;
    for (int i = 0; i < kVariables; ++i) {
      for (int j = i; j < kVariables; ++j, ++k) {
        r.h(k) = a.h(k) * b.value_ + b.h(k) * a.value_ + (a.g(i) * b.g(j) + b.g(i) * a.g(j));
      }
    }
    return r;
  }
  friend Jet operator*(const Jet& a, double b) {
    Jet r(a.value_ * b);
    for (int i = 0; i < kVariables; ++i) r.g(i) = a.g(i) * b;
    for (int k = 0; k < kHessianEntries; ++k) r.h(k) = a.h(k) * b;
    return r;
  }
  friend Jet operator*(double a, const Jet& b) { return b * a; }

  friend Jet operator/(const Jet& a, const Jet& b) {
    Jet r(a.value_ / b.value_);
    const double inverse_square = 1.0 / (b.value_ * b.value_);
    for (int i = 0; i < kVariables; ++i) {
      r.g(i) = (a.g(i) * b.value_ - b.g(i) * a.value_) * inverse_square;
    }
    // From a = r b: a'' = r'' b + r b'' + r' b'^T + b' r'^T.
    const double inverse = 1.0 / b.value_;
    int k = 0;
    for (int i = 0; i < kVariables; ++i) {
      for (int j = i; j < kVariables; ++j, ++k) {
        r.h(k) = (a.h(k) - r.value_ * b.h(k) - (r.g(i) * b.g(j) + b.g(i) * r.g(j))) * inverse;
      }
    }
    return r;
  }
  friend Jet operator/(const Jet& a, double b) {
    Jet r(a.value_ / b);
    const double inverse = 1.0 / b;
    for (int i = 0; i < kVariables; ++i) r.g(i) = a.g(i) * inverse;
    for (int k = 0; k < kHessianEntries; ++k) r.h(k) = a.h(k) * inverse;
    return r;
  }
  friend Jet operator/(double a, const Jet& b) {
    const double first = -a / (b.value_ * b.value_);
    return chain(b, a / b.value_, first, -2.0 * first / b.value_);
  }

  Jet& operator+=(const Jet& b) { return *this = *this + b; }
  Jet& operator-=(const Jet& b) { return *this = *this - b; }
  Jet& operator*=(const Jet& b) { return *this = *this * b; }
  Jet& operator/=(const Jet& b) { return *this = *this / b; }
  Jet& operator+=(double b) { return *this = *this + b; }
  Jet& operator-=(double b) { return *this = *this - b; }
  Jet& operator*=(double b) { return *this = *this * b; }
  Jet& operator/=(double b) { return *this = *this / b; }

  friend bool operator<(const Jet& a, const Jet& b) { return a.value_ < b.value_; }
  friend bool operator>(const Jet& a, const Jet& b) { return a.value_ > b.value_; }
  friend bool operator<=(const Jet& a, const Jet& b) { return a.value_ <= b.value_; }
  friend bool operator>=(const Jet& a, const Jet& b) { return a.value_ >= b.value_; }
  friend bool operator==(const Jet& a, const Jet& b) { return a.value_ == b.value_; }
  friend bool operator!=(const Jet& a, const Jet& b) { return a.value_ != b.value_; }

  // phi(a) from phi(a.value) = value, phi' = first, phi'' = second.
  static Jet chain(const Jet& a, double value, double first, double second) {
    Jet r(value);
    for (int i = 0; i < kVariables; ++i) r.g(i) = a.g(i) * first;
    int k = 0;
    for (int i = 0; i < kVariables; ++i) {
      for (int j = i; j < kVariables; ++j, ++k) {
        r.h(k) = first * a.h(k) + second * (a.g(i) * a.g(j));
      }
    }
    return r;
  }

 private:
  double& g(int i) { return gradient_[static_cast<std::size_t>(i)]; }
  double g(int i) const { return gradient_[static_cast<std::size_t>(i)]; }
  double& h(int k) { return hessian_[static_cast<std::size_t>(k)]; }
  double h(int k) const { return hessian_[static_cast<std::size_t>(k)]; }

  double value_ = 0.0;
  std::array<double, kVariables> gradient_{};
  std::array<double, kHessianEntries> hessian_{};
};

// The elementary functions, with Eigen's first derivatives (autodiff::Dual) for each.
inline Jet sqrt(const Jet& a) {
  const double s = std::sqrt(a.value());
  const double first = 0.5 / s;
  return Jet::chain(a, s, first, -0.5 * first / a.value());
}
inline Jet exp(const Jet& a) {
  const double e = std::exp(a.value());
  return Jet::chain(a, e, e, e);
}
inline Jet log(const Jet& a) {
  const double first = 1.0 / a.value();
  return Jet::chain(a, std::log(a.value()), first, -first * first);
}
inline Jet sin(const Jet& a) {
  const double s = std::sin(a.value());
  return Jet::chain(a, s, std::cos(a.value()), -s);
}
inline Jet cos(const Jet& a) {
  const double c = std::cos(a.value());
  return Jet::chain(a, c, -std::sin(a.value()), -c);
}
inline Jet pow(const Jet& a, double y) {
  return Jet::chain(a, std::pow(a.value(), y), y * std::pow(a.value(), y - 1),
                    y * (y - 1) * std::pow(a.value(), y - 2));
}
inline Jet abs(const Jet& a) {
  return a.value() < 0 ? -a : a;
}

}  // namespace escape::autodiff

namespace Eigen {

template <>
struct NumTraits<escape::autodiff::Jet> : NumTraits<double> {
  using Real = escape::autodiff::Jet;
  using NonInteger = escape::autodiff::Jet;
  using Nested = escape::autodiff::Jet;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 15,
    AddCost = 15,
    MulCost = 60,
  };
};

template <class BinaryOp>
struct ScalarBinaryOpTraits<escape::autodiff::Jet, double, BinaryOp> {
  using ReturnType = escape::autodiff::Jet;
};
template <class BinaryOp>
struct ScalarBinaryOpTraits<double, escape::autodiff::Jet, BinaryOp> {
  using ReturnType = escape::autodiff::Jet;
};

}  // namespace Eigen

namespace escape::autodiff {

// The state seeded as independent variables.
inline StateT<Jet> seed_jet(const State& z) {
  StateT<Jet> x;
  for (int i = 0; i < kStateDimension; ++i) x[i] = Jet::variable(z[i], i);
  return x;
}

}  // namespace escape::autodiff
