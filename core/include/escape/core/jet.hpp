#pragma once
// autodiff::JetOf<D>: a second-order forward-mode scalar in D state variables, carrying a
// value, its gradient and its (symmetric) Hessian; autodiff::Jet is the 2-DOF one (D = 4),
// the N-DOF layer uses D = 2N. One evaluation of a model template with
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
#include <concepts>

#include "escape/core/elementary_functions.hpp"
#include "escape/core/types.hpp"

namespace escape::autodiff {

template <int D>
class JetOf {
  using Jet = JetOf;

 public:
  static constexpr int kVariables = D;
  // The upper triangle of the Hessian, row by row: (0,0) (0,1) .. (0,D-1) (1,1) .. (D-1,D-1).
  static constexpr int kHessianEntries = kVariables * (kVariables + 1) / 2;

  JetOf() = default;
  JetOf(double value) : value_(value) {}  // NOLINT(google-explicit-constructor): a constant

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

  // phi(a, b) from its value, first partials (d/da, d/db) and second partials.
  struct SecondPartials {
    double aa, ab, bb;
  };
  static Jet chain(const Jet& a, const Jet& b, double value, double first_a, double first_b,
                   const SecondPartials& second) {
    Jet r(value);
    for (int i = 0; i < kVariables; ++i) r.g(i) = a.g(i) * first_a + b.g(i) * first_b;
    int k = 0;
    for (int i = 0; i < kVariables; ++i) {
      for (int j = i; j < kVariables; ++j, ++k) {
        r.h(k) = first_a * a.h(k) + first_b * b.h(k) + second.aa * (a.g(i) * a.g(j)) +
                 second.bb * (b.g(i) * b.g(j)) + second.ab * (a.g(i) * b.g(j) + b.g(i) * a.g(j));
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

using Jet = JetOf<kStateDimension>;

// The elementary functions (elementary_functions.hpp), with the first derivatives of the
// dual numbers for each.
template <int D>
JetOf<D> sqrt(const JetOf<D>& a) {
  const double s = std::sqrt(a.value());
  const double first = 0.5 / s;
  return JetOf<D>::chain(a, s, first, -0.5 * first / a.value());
}
template <int D>
JetOf<D> cbrt(const JetOf<D>& a) {
  const double c = std::cbrt(a.value());
  const double first = derivative::cbrt_from_value(c);
  return JetOf<D>::chain(a, c, first, -6.0 * c * (first * first * first));
}
template <int D>
JetOf<D> exp(const JetOf<D>& a) {
  const double e = std::exp(a.value());
  return JetOf<D>::chain(a, e, e, e);
}
template <int D>
JetOf<D> log(const JetOf<D>& a) {
  const double first = 1.0 / a.value();
  return JetOf<D>::chain(a, std::log(a.value()), first, -first * first);
}
template <int D, std::integral Integer>
JetOf<D> pow(const JetOf<D>& a, Integer integer) {
  const int n = static_cast<int>(integer);
  if (n == 0) return JetOf<D>(1.0);
  if (n == 1) return a;
  const double second = static_cast<double>(n) * (n - 1) * std::pow(a.value(), n - 2);
  return JetOf<D>::chain(a, std::pow(a.value(), n), derivative::pow(a.value(), n), second);
}
template <int D>
JetOf<D> pow(const JetOf<D>& a, double y) {
  if (const auto n = derivative::integer_exponent(y)) return pow(a, *n);
  return JetOf<D>::chain(a, std::pow(a.value(), y), derivative::pow(a.value(), y),
                         y * (y - 1.0) * std::pow(a.value(), y - 2.0));
}
template <int D>
JetOf<D> sin(const JetOf<D>& a) {
  const double s = std::sin(a.value());
  return JetOf<D>::chain(a, s, std::cos(a.value()), -s);
}
template <int D>
JetOf<D> cos(const JetOf<D>& a) {
  const double c = std::cos(a.value());
  return JetOf<D>::chain(a, c, -std::sin(a.value()), -c);
}
template <int D>
JetOf<D> tan(const JetOf<D>& a) {
  const double t = std::tan(a.value());
  const double first = derivative::tan(a.value());
  return JetOf<D>::chain(a, t, first, 2.0 * t * first);
}
template <int D>
JetOf<D> asin(const JetOf<D>& a) {
  const double first = derivative::asin(a.value());
  return JetOf<D>::chain(a, std::asin(a.value()), first, a.value() * (first * first * first));
}
template <int D>
JetOf<D> acos(const JetOf<D>& a) {
  const double first = derivative::acos(a.value());
  return JetOf<D>::chain(a, std::acos(a.value()), first, a.value() * (first * first * first));
}
template <int D>
JetOf<D> atan(const JetOf<D>& a) {
  const double first = derivative::atan(a.value());
  return JetOf<D>::chain(a, std::atan(a.value()), first, -2.0 * a.value() * (first * first));
}
template <int D>
JetOf<D> sinh(const JetOf<D>& a) {
  const double s = std::sinh(a.value());
  return JetOf<D>::chain(a, s, derivative::sinh(a.value()), s);
}
template <int D>
JetOf<D> cosh(const JetOf<D>& a) {
  const double c = std::cosh(a.value());
  return JetOf<D>::chain(a, c, derivative::cosh(a.value()), c);
}
template <int D>
JetOf<D> tanh(const JetOf<D>& a) {
  const double t = std::tanh(a.value());
  const double first = derivative::tanh(a.value());
  return JetOf<D>::chain(a, t, first, -2.0 * t * first);
}
template <int D>
JetOf<D> abs(const JetOf<D>& a) {
  return JetOf<D>::chain(a, std::abs(a.value()), derivative::abs(a.value()), 0.0);
}
template <int D>
JetOf<D> atan2(const JetOf<D>& y, const JetOf<D>& x) {
  const double yv = y.value(), xv = x.value();
  const auto first = derivative::atan2(yv, xv);
  const double r2 = yv * yv + xv * xv;
  const double r4 = r2 * r2;
  return JetOf<D>::chain(y, x, std::atan2(yv, xv), first.first, first.second,
                         {-2.0 * xv * yv / r4, (yv * yv - xv * xv) / r4, 2.0 * xv * yv / r4});
}
template <int D>
JetOf<D> atan2(const JetOf<D>& y, double x) {
  return atan2(y, JetOf<D>(x));
}
template <int D>
JetOf<D> atan2(double y, const JetOf<D>& x) {
  return atan2(JetOf<D>(y), x);
}
template <int D>
JetOf<D> hypot(const JetOf<D>& x, const JetOf<D>& y) {
  const double xv = x.value(), yv = y.value();
  const double h = std::hypot(xv, yv);
  const auto first = derivative::hypot_from_value(xv, yv, h);
  const double h3 = h * h * h;
  return JetOf<D>::chain(x, y, h, first.first, first.second,
                         {yv * yv / h3, -xv * yv / h3, xv * xv / h3});
}
template <int D>
JetOf<D> hypot(const JetOf<D>& x, double y) {
  return hypot(x, JetOf<D>(y));
}
template <int D>
JetOf<D> hypot(double x, const JetOf<D>& y) {
  return hypot(JetOf<D>(x), y);
}

}  // namespace escape::autodiff

namespace Eigen {

template <int D>
struct NumTraits<escape::autodiff::JetOf<D>> : NumTraits<double> {
  using Real = escape::autodiff::JetOf<D>;
  using NonInteger = escape::autodiff::JetOf<D>;
  using Nested = escape::autodiff::JetOf<D>;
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

template <int D, class BinaryOp>
struct ScalarBinaryOpTraits<escape::autodiff::JetOf<D>, double, BinaryOp> {
  using ReturnType = escape::autodiff::JetOf<D>;
};
template <int D, class BinaryOp>
struct ScalarBinaryOpTraits<double, escape::autodiff::JetOf<D>, BinaryOp> {
  using ReturnType = escape::autodiff::JetOf<D>;
};

}  // namespace Eigen

namespace escape::autodiff {

// The state seeded as independent variables.
template <int D>
Eigen::Matrix<JetOf<D>, D, 1> seed_jet(const Eigen::Matrix<double, D, 1>& z) {
  Eigen::Matrix<JetOf<D>, D, 1> x;
  for (int i = 0; i < D; ++i) x[i] = JetOf<D>::variable(z[i], i);
  return x;
}

}  // namespace escape::autodiff
