#pragma once
// Forward-mode automatic differentiation of functions of the state z, with Eigen's
// AutoDiffScalar. First derivatives use a dual number with one component per state
// coordinate (DualOf<4> for a 2-DOF system, DualOf<2N> in N DOF); second derivatives nest it
// (Dual2Of), or use the second-order Jet (jet.hpp, 2 DOF), which gives value, gradient and
// Hessian in one cheaper pass. Model code is written once as a template in the scalar type
// and never differentiated by hand.

#include <Eigen/Core>
#include <concepts>
#include <unsupported/Eigen/AutoDiff>

#include "escape/core/elementary_functions.hpp"
#include "escape/core/jet.hpp"
#include "escape/core/types.hpp"

namespace escape::autodiff::detail {

// The plain (evaluated) dual number of a dual expression, and its value's scalar (double, or
// the inner dual number of a nested one).
template <class DerType>
using DualPlain = typename Eigen::internal::remove_all<DerType>::type::PlainObject;
template <class DerType>
using DualScalar =
    typename Eigen::internal::traits<typename Eigen::internal::remove_all<DerType>::type>::Scalar;
template <class DerType>
using DualResult = Eigen::AutoDiffScalar<DualPlain<DerType>>;

// phi(x) from phi(x.value()) = value and phi'(x.value()) = first.
template <class DerType>
DualResult<DerType> chain(const Eigen::AutoDiffScalar<DerType>& x, const DualScalar<DerType>& value,
                          const DualScalar<DerType>& first) {
  return DualResult<DerType>(value, DualPlain<DerType>(x.derivatives() * first));
}
// phi(a, b) from its value and its partial derivatives.
template <class DerA, class DerB>
DualResult<DerA> chain(const Eigen::AutoDiffScalar<DerA>& a, const Eigen::AutoDiffScalar<DerB>& b,
                       const DualScalar<DerA>& value, const DualScalar<DerA>& first_a,
                       const DualScalar<DerA>& first_b) {
  return DualResult<DerA>(value,
                          DualPlain<DerA>(a.derivatives() * first_a + b.derivatives() * first_b));
}
// The constant c in the dual numbers of x.
template <class DerType>
DualResult<DerType> constant_like(const Eigen::AutoDiffScalar<DerType>&, double c) {
  return DualResult<DerType>(DualScalar<DerType>(c));
}
// The real part of a constant exponent given in a (possibly nested) dual scalar.
inline double real_part(double x) {
  return x;
}
template <class DerType>
double real_part(const Eigen::AutoDiffScalar<DerType>& x) {
  return real_part(x.value());
}

}  // namespace escape::autodiff::detail

// The elementary functions of elementary_functions.hpp for Eigen's AutoDiffScalar, where
// Eigen 3.4 has none (atan, cbrt, hypot, pow(x, int), atan2 and hypot of a dual and a double)
// or one that fails for the nested duals of second derivatives (abs and pow do not compile
// for them) or is slower than it need be (atan2's derivatives of dynamic size). In Eigen's
// namespace, where argument-dependent lookup finds them. Those with Eigen's own signature are
// constrained (`requires true`) so that they, the more constrained templates, are chosen
// over Eigen's (C++20 partial ordering by constraints).
namespace Eigen {

template <class DerType>
requires true escape::autodiff::detail::DualResult<DerType> abs(const AutoDiffScalar<DerType>& x) {
  using std::abs;
  namespace ad = escape::autodiff;
  return ad::detail::chain(x, ad::detail::DualScalar<DerType>(abs(x.value())),
                           ad::detail::DualScalar<DerType>(ad::derivative::abs(x.value())));
}

// An integer type only: a double exponent must not convert to int (for the nested duals,
// whose exponent parameter below is a dual, that conversion would be the better match).
template <class DerType, std::integral Integer>
escape::autodiff::detail::DualResult<DerType> pow(const AutoDiffScalar<DerType>& x,
                                                  Integer integer) {
  const int n = static_cast<int>(integer);
  using std::pow;
  namespace ad = escape::autodiff;
  if (n == 0) return ad::detail::constant_like(x, 1.0);
  if (n == 1) return x;
  return ad::detail::chain(x, ad::detail::DualScalar<DerType>(pow(x.value(), n)),
                           ad::detail::DualScalar<DerType>(ad::derivative::pow(x.value(), n)));
}

template <class DerType>
requires true escape::autodiff::detail::DualResult<DerType> pow(
    const AutoDiffScalar<DerType>& x,
    const typename internal::traits<typename internal::remove_all<DerType>::type>::Scalar& y) {
  using std::pow;
  namespace ad = escape::autodiff;
  const double exponent = ad::detail::real_part(y);
  if (const auto n = ad::derivative::integer_exponent(exponent)) return pow(x, *n);
  return ad::detail::chain(
      x, ad::detail::DualScalar<DerType>(pow(x.value(), exponent)),
      ad::detail::DualScalar<DerType>(ad::derivative::pow(x.value(), exponent)));
}

template <class DerType>
escape::autodiff::detail::DualResult<DerType> cbrt(const AutoDiffScalar<DerType>& x) {
  using std::cbrt;
  namespace ad = escape::autodiff;
  const ad::detail::DualScalar<DerType> c = cbrt(x.value());
  return ad::detail::chain(x, c,
                           ad::detail::DualScalar<DerType>(ad::derivative::cbrt_from_value(c)));
}

template <class DerType>
escape::autodiff::detail::DualResult<DerType> atan(const AutoDiffScalar<DerType>& x) {
  using std::atan;
  namespace ad = escape::autodiff;
  return ad::detail::chain(x, ad::detail::DualScalar<DerType>(atan(x.value())),
                           ad::detail::DualScalar<DerType>(ad::derivative::atan(x.value())));
}

template <class DerTypeA, class DerTypeB>
requires true escape::autodiff::detail::DualResult<DerTypeA> atan2(
    const AutoDiffScalar<DerTypeA>& a, const AutoDiffScalar<DerTypeB>& b) {
  using std::atan2;
  namespace ad = escape::autodiff;
  using S = ad::detail::DualScalar<DerTypeA>;
  const auto first = ad::derivative::atan2(S(a.value()), S(b.value()));
  return ad::detail::chain(a, b, S(atan2(a.value(), b.value())), first.first, first.second);
}
template <class DerType>
escape::autodiff::detail::DualResult<DerType> atan2(const AutoDiffScalar<DerType>& y, double x) {
  return atan2(y, escape::autodiff::detail::constant_like(y, x));
}
template <class DerType>
escape::autodiff::detail::DualResult<DerType> atan2(double y, const AutoDiffScalar<DerType>& x) {
  return atan2(escape::autodiff::detail::constant_like(x, y), x);
}

template <class DerTypeA, class DerTypeB>
escape::autodiff::detail::DualResult<DerTypeA> hypot(const AutoDiffScalar<DerTypeA>& a,
                                                     const AutoDiffScalar<DerTypeB>& b) {
  using std::hypot;
  namespace ad = escape::autodiff;
  using S = ad::detail::DualScalar<DerTypeA>;
  const S h = hypot(a.value(), b.value());
  const auto first = ad::derivative::hypot_from_value(S(a.value()), S(b.value()), h);
  return ad::detail::chain(a, b, h, first.first, first.second);
}
template <class DerType>
escape::autodiff::detail::DualResult<DerType> hypot(const AutoDiffScalar<DerType>& x, double y) {
  return hypot(x, escape::autodiff::detail::constant_like(x, y));
}
template <class DerType>
escape::autodiff::detail::DualResult<DerType> hypot(double x, const AutoDiffScalar<DerType>& y) {
  return hypot(escape::autodiff::detail::constant_like(y, x), y);
}

}  // namespace Eigen

namespace escape::autodiff {

// Dual numbers carrying the derivatives along the D coordinates of a state.
template <int D>
using DualOf = Eigen::AutoDiffScalar<Eigen::Matrix<double, D, 1>>;
template <int D>
using Dual2Of = Eigen::AutoDiffScalar<Eigen::Matrix<DualOf<D>, D, 1>>;

using Dual = DualOf<kStateDimension>;
using Dual2 = Dual2Of<kStateDimension>;

template <int D>
Eigen::Matrix<DualOf<D>, D, 1> seed(const Eigen::Matrix<double, D, 1>& z) {
  Eigen::Matrix<DualOf<D>, D, 1> x;
  for (int i = 0; i < D; ++i) {
    x[i] = DualOf<D>(z[i], D, i);
  }
  return x;
}

template <int D>
Eigen::Matrix<Dual2Of<D>, D, 1> seed2(const Eigen::Matrix<double, D, 1>& z) {
  Eigen::Matrix<Dual2Of<D>, D, 1> x;
  for (int i = 0; i < D; ++i) {
    x[i].value() = DualOf<D>(z[i], D, i);
    x[i].derivatives().resize(D);
    for (int j = 0; j < D; ++j) {
      x[i].derivatives()[j] = DualOf<D>(i == j ? 1.0 : 0.0);
      x[i].derivatives()[j].derivatives().setZero();
    }
  }
  return x;
}

// Gradient of a scalar function f(Eigen::Matrix<T, D, 1>) -> T at z.
template <int D, class F>
Eigen::Matrix<double, D, 1> gradient(F&& f, const Eigen::Matrix<double, D, 1>& z) {
  const DualOf<D> y = f(seed(z));
  return y.derivatives();
}

// Hessian of a scalar function f(Eigen::Matrix<T, D, 1>) -> T at z.
template <int D, class F>
Eigen::Matrix<double, D, D> hessian(F&& f, const Eigen::Matrix<double, D, 1>& z) {
  const Dual2Of<D> y = f(seed2(z));
  Eigen::Matrix<double, D, D> h;
  for (int i = 0; i < D; ++i) {
    for (int j = 0; j < D; ++j) {
      h(i, j) = y.derivatives()[i].derivatives()[j];
    }
  }
  return 0.5 * (h + h.transpose());  // exact up to round-off; symmetrize the last bit
}

// Jacobian of a vector function f(Eigen::Matrix<T, D, 1>) -> Eigen::Matrix<T, R, 1> at z.
template <int R, int D, class F>
Eigen::Matrix<double, R, D> jacobian(F&& f, const Eigen::Matrix<double, D, 1>& z) {
  const Eigen::Matrix<DualOf<D>, R, 1> y = f(seed(z));
  Eigen::Matrix<double, R, D> jac;
  for (int i = 0; i < R; ++i) {
    jac.row(i) = y[i].derivatives().transpose();
  }
  return jac;
}

}  // namespace escape::autodiff
