#pragma once
// Internal to the stable-manifold boundaries (stable_manifold_boundary.cpp for a planar
// problem, stable_manifold_shooting.cpp for any other): the refinement of a start point onto
// W^s, one code for both state types.
//
// The start point sigma moves along the unstable eigenvector u1 so that its forward orbit ends
// on the quadratic graph of W^s,
//   R(u) = n . dz(tf) - g(c(tf)) = 0,   dz(tf) = z(tf) - z*,  c = B^T (dz - (n . dz) u1),
// which contracts the graph's error by exp(-beta1 tf). An error of u grows like exp(beta1 t)
// forward, so tf grows in stages of 3 / beta1, one Newton step each (the deviation at the end
// stays ~e^3 times the remaining error: R is close to linear in u). The last stage carries the
// tangents too and adds du/d(unknowns) = -R_p / R_u to them.
//
// A seed from a previous refined shot nearby (within kSeedRadius in the unknowns) predicts
// the correction to second order in the step, so only the last (longest) stage is flown;
// within kSeedSkipRadius the prediction's second-order error (~ du distance^2, contracted
// again by the backward flight) is far below the tolerance and replaces the flight.

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "escape/core/flow.hpp"

namespace escape::detail {

constexpr double kSeedRadius = 1e-2;
constexpr double kSeedSkipRadius = 3e-4;

// The correction along u1 of one refined shot and its gradient in the unknowns, for the next
// shot nearby.
template <class Unknowns>
struct RefineSeed {
  Unknowns at;
  double du = 0.0;
  Unknowns gradient;
  double correction = 0.0;  // the last flown Newton correction, relative to |sigma - z*|
};

// How one refinement went: the seed for the next shot, and whether it flew.
template <class Unknowns>
struct Refinement {
  bool ok = false;
  bool flown = false;  // false: the seed's prediction replaced the flight
  std::string failure;
  RefineSeed<Unknowns> seed;
};

// What the refinement needs of the saddle's chart (references, valid during the call): the
// equilibrium z*, u1, the left eigenvector n, the orthonormal basis B of E^s, the quadratic
// graph G over it, the flows (the early stages only predict u for the last one: a looser
// tolerance does) and the stages of `step` each.
template <class System, class Z, class Basis, class Graph>
struct RefinementChart {
  const System& system;
  const Z& eq;
  const Z& unstable;
  const Z& left;
  const Basis& basis;
  const Graph& graph;
  const FlowOptions& flow;
  const FlowOptions& coarse_flow;
  double step = 0.0;
  int stages = 1;
};

// Refines sigma (and its tangents in the unknowns x) onto W^s, from `seed` when there is one.
template <class System, class Z, class Basis, class Graph, class Tangents, class Unknowns>
Refinement<Unknowns> refine_onto_manifold(const RefinementChart<System, Z, Basis, Graph>& chart,
                                          Z& sigma, Tangents& tangents, const Unknowns& x,
                                          const RefineSeed<Unknowns>* seed, long* integrations) {
  using Coordinates = Eigen::Matrix<double, Basis::ColsAtCompileTime, 1>;
  const Eigen::Index n = x.size();
  Refinement<Unknowns> out;
  double total = 0.0;
  int first = 1;
  const double distance = seed != nullptr ? (x - seed->at).norm() : kSeedRadius + 1.0;
  if (distance <= kSeedRadius) {
    total = seed->du + seed->gradient.dot(x - seed->at);
    sigma += total * chart.unstable;
    first = chart.stages;
  }
  if (distance <= kSeedSkipRadius) {
    for (Eigen::Index k = 0; k < n; ++k) tangents.col(k) += seed->gradient[k] * chart.unstable;
    out.ok = true;
    out.seed = RefineSeed<Unknowns>{x, total, seed->gradient, seed->correction};
    return out;
  }
  for (int stage = first; stage <= chart.stages; ++stage) {
    const bool last = stage == chart.stages;
    Tangents v(chart.eq.size(), last ? n + 1 : 1);
    v.col(0) = chart.unstable;
    if (last) v.rightCols(n) = tangents;
    ++*integrations;
    const auto r = integrate_variational(chart.system, sigma, v, 0.0, stage * chart.step, {},
                                         last ? chart.flow : chart.coarse_flow);
    if (r.flow.stop != FlowStop::kReachedEnd) {
      out.failure = "the forward refinement flight failed: " + r.flow.message;
      return out;
    }
    const Z dz = r.flow.z_final - chart.eq;
    const Coordinates c = chart.basis.transpose() * (dz - chart.left.dot(dz) * chart.unstable);
    const Coordinates gc = chart.graph * c;
    const double residual = chart.left.dot(dz) - 0.5 * c.dot(gc);
    auto derivative = [&](const Z& t) {
      return chart.left.dot(t) -
             gc.dot(chart.basis.transpose() * (t - chart.left.dot(t) * chart.unstable));
    };
    const double slope = derivative(r.tangents_final.col(0));
    if (!(std::abs(slope) > 0.0) || !std::isfinite(residual)) {
      out.failure = "the forward refinement has no slope in the unstable coordinate";
      return out;
    }
    const double du = -residual / slope;
    sigma += du * chart.unstable;
    total += du;
    if (last) {
      Unknowns gradient(n);
      for (Eigen::Index k = 0; k < n; ++k) {
        gradient[k] = -derivative(r.tangents_final.col(k + 1)) / slope;
        tangents.col(k) += gradient[k] * chart.unstable;
      }
      out.seed = RefineSeed<Unknowns>{x, total, gradient, std::abs(du) / (sigma - chart.eq).norm()};
    }
  }
  out.ok = true;
  out.flown = true;
  return out;
}

}  // namespace escape::detail
