#include "escape/manifolds/neck_width.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Samples of the reaction line per reach of the section: the turn is located to a quarter of
// the reach, which is all the half-way rule needs.
constexpr int kStepsPerReach = 4;
constexpr int kMaxSteps = 100000;  // factor x reach is reached long before (factor < 2.5e4)
constexpr int kMomentumIterations = 30;

// The state at rest at the positions of z: the momenta minimizing H(q, .), by Newton from
// those of z. Nothing where H is not convex in the momenta or the iteration does not settle.
std::optional<VectorXd> at_rest(const DynamicalSystem& h, VectorXd z, int n) {
  for (int iteration = 0; iteration < kMomentumIterations; ++iteration) {
    const VectorXd g = h.hamiltonian_gradient(z).tail(n);
    const MatrixXd hpp = h.hamiltonian_hessian(z).bottomRightCorner(n, n);
    if (!g.allFinite() || !hpp.allFinite()) return std::nullopt;
    const Eigen::LLT<MatrixXd> llt(hpp);
    if (llt.info() != Eigen::Success) return std::nullopt;
    const VectorXd step = llt.solve(g);
    z.tail(n) -= step;
    if (step.norm() <= 1e-12 * (1.0 + z.tail(n).norm())) return z;
  }
  return std::nullopt;
}

// |xi| where the energy at rest along the reaction line z* + s e (positions) stops falling on
// the side `side` (+1: increasing xi), or ends at a singularity; nothing within factor x reach.
std::optional<double> turn_on_side(const DynamicalSystem& h, const VectorXd& z_star,
                                   const VectorXd& l, const VectorXd& e, double reach,
                                   double factor, int side) {
  const int n = static_cast<int>(z_star.size() / 2);
  const double rate = l.head(n).dot(e);  // d xi / ds at fixed momenta, > 0
  const double ds = reach / (kStepsPerReach * rate);
  VectorXd z = z_star;
  bool falling = false;
  for (int k = 1; k <= kMaxSteps; ++k) {
    VectorXd trial = z;
    trial.head(n) = z_star.head(n) + (side * k * ds) * e;
    const std::optional<VectorXd> rest = at_rest(h, trial, n);
    if (!rest) {
      // No energy at rest here: a singularity of H (its derivatives are not finite), a turn;
      // or H is not convex in the momenta: the landscape says nothing.
      const bool singular =
          !h.hamiltonian_gradient(trial).allFinite() || !std::isfinite(h.hamiltonian(trial));
      if (singular) return std::abs(l.dot(trial - z_star));
      return std::nullopt;
    }
    const double xi = std::abs(l.dot(*rest - z_star));
    const VectorXd g = h.hamiltonian_gradient(*rest);
    if (!g.allFinite() || !std::isfinite(h.hamiltonian(*rest))) return xi;
    const double slope = side * g.head(n).dot(e);
    if (slope < 0.0) {
      falling = true;
    } else if (falling) {
      return xi;
    }
    if (xi > factor * reach) return std::nullopt;
    z = *rest;
  }
  return std::nullopt;
}

NeckWidth neck_width(const DynamicalSystem& h, const VectorXd& z_star, const VectorXd& functional,
                     const VectorXd& unstable, double reach, double factor) {
  if (!(reach > 0.0) || !std::isfinite(reach)) {
    throw std::invalid_argument("default_neck_width: the section's reach must be > 0, got " +
                                format_number(reach));
  }
  if (!(factor > 1.0) || !std::isfinite(factor)) {
    throw std::invalid_argument("default_neck_width: the factor must be a finite number > 1, got " +
                                format_number(factor));
  }
  NeckWidth w;
  w.reach = reach;
  w.factor = factor;
  w.half_width = factor * reach;
  w.reason = format_number(factor) + " x the section's reach |xi| = " + format_number(reach);
  const int n = static_cast<int>(z_star.size() / 2);
  VectorXd e = unstable.head(n);
  const double rate = functional.head(n).dot(e);
  if (!(std::abs(rate) > 1e-8 * e.norm() * functional.head(n).norm())) return w;
  e *= (rate > 0.0 ? 1.0 : -1.0) / e.norm();
  for (const int side : {1, -1}) {
    const std::optional<double> turn = turn_on_side(h, z_star, functional, e, reach, factor, side);
    (side > 0 ? w.turn_plus : w.turn_minus) = turn;
    if (!turn || !(*turn > reach)) continue;  // none, or the section lies past it
    const double limit = 0.5 * *turn > reach ? 0.5 * *turn : 0.5 * (reach + *turn);
    if (limit < w.half_width) {
      w.half_width = limit;
      w.reason = "half way to where the energy landscape along the reaction line turns, at xi = " +
                 format_number(side * *turn) + " (" + format_number(factor) +
                 " x the section's reach would reach past it)";
    }
  }
  return w;
}

}  // namespace

NeckWidth default_neck_width(const DynamicalSystem& system, const Saddle& saddle,
                             const NeckCoordinate& xi, double reach, double factor) {
  return neck_width(system, saddle.state(), xi.functional(), VectorXd(saddle.normal_form.C.col(0)),
                    reach, factor);
}

}  // namespace escape
