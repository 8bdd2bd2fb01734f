#pragma once
// The saddle's own neck coordinate xi(z) = l . (z - z*), with l = (row q1 - row p1) of C^-1
// scaled so that d xi / d q_neck = 1: the paper's q1 - p1 (proportional to qbar1 for the
// stationary ball), which follows a tilted neck (rotating frames, shifted equilibria,
// imperfect arches). Its sign tells the side of the neck a state is on; the neck classifier
// bounds the neck by {xi = -w} and {xi = +w}.

#include <vector>

#include "escape/core/saddle.hpp"
#include "escape/core/types.hpp"

namespace escape {

class NeckCoordinate {
 public:
  // Throws std::invalid_argument if the normal form's neck direction has no q_neck part.
  explicit NeckCoordinate(const Saddle& saddle);

  double operator()(const State& z) const { return functional_.dot(z - equilibrium_); }
  const State& functional() const { return functional_; }
  const State& equilibrium() const { return equilibrium_; }

 private:
  State equilibrium_;
  State functional_;
};

// The range of xi over a set of states.
struct NeckReach {
  double min = 0.0;
  double max = 0.0;

  double extent() const;                                   // max |xi|
  bool crosses() const { return min < 0.0 && max > 0.0; }  // both sides of xi = 0
};

// Throws std::invalid_argument for no states.
NeckReach neck_reach(const NeckCoordinate& xi, const std::vector<State>& states);

}  // namespace escape
