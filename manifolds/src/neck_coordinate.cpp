#include "escape/manifolds/neck_coordinate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace escape {

NeckCoordinate::NeckCoordinate(Eigen::VectorXd equilibrium, const Eigen::MatrixXd& C_inverse)
    : equilibrium_(std::move(equilibrium)) {
  const Eigen::Index n = C_inverse.rows() / 2;
  const Eigen::VectorXd l = (C_inverse.row(0) - C_inverse.row(n)).transpose();
  const int a = 0;  // the normal form's neck coordinate (its options' default)
  if (std::abs(l[a]) < 1e-14 * l.norm()) {
    throw std::invalid_argument("NeckCoordinate: the neck coordinate does not involve q_neck");
  }
  functional_ = l / l[a];
}

NeckCoordinate::NeckCoordinate(const Saddle& saddle)
    : NeckCoordinate(saddle.state(), saddle.normal_form.C_inverse) {}

double NeckReach::extent() const {
  return std::max(std::abs(min), std::abs(max));
}

template <class States>
NeckReach neck_reach(const NeckCoordinate& xi, const States& states) {
  if (states.empty()) throw std::invalid_argument("neck_reach: no states");
  NeckReach reach{xi(states.front()), xi(states.front())};
  for (const auto& z : states) {
    const double x = xi(z);
    reach.min = std::min(reach.min, x);
    reach.max = std::max(reach.max, x);
  }
  return reach;
}

template NeckReach neck_reach(const NeckCoordinate&, const std::vector<State>&);
template NeckReach neck_reach(const NeckCoordinate&, const std::vector<Eigen::VectorXd>&);

}  // namespace escape
