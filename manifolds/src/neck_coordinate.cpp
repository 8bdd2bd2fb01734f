#include "escape/manifolds/neck_coordinate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace escape {

NeckCoordinate::NeckCoordinate(const Saddle& saddle) : equilibrium_(saddle.state()) {
  const Matrix4& ci = saddle.normal_form.C_inverse;
  const State l = (ci.row(0) - ci.row(2)).transpose();
  const int a = 0;  // the normal form's neck coordinate (NormalFormOptions default)
  if (std::abs(l[a]) < 1e-14 * l.norm()) {
    throw std::invalid_argument("NeckCoordinate: the neck coordinate does not involve q_neck");
  }
  functional_ = l / l[a];
}

double NeckReach::extent() const {
  return std::max(std::abs(min), std::abs(max));
}

NeckReach neck_reach(const NeckCoordinate& xi, const std::vector<State>& states) {
  if (states.empty()) throw std::invalid_argument("neck_reach: no states");
  NeckReach reach{xi(states.front()), xi(states.front())};
  for (const State& z : states) {
    const double x = xi(z);
    reach.min = std::min(reach.min, x);
    reach.max = std::max(reach.max, x);
  }
  return reach;
}

}  // namespace escape
