#pragma once
// The settings and vectors of the kick tests (their saddles: general_saddle,
// manifold_test_support.hpp).

#include <map>
#include <memory>
#include <string>

#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "manifold_test_support.hpp"

namespace escape::testing {

using Settings = std::map<std::string, std::string>;

// The rotating damped ball of the paper (omega = 1, c_d = 0.5).
inline const Settings kDampedBall = {{"omega", "1"}, {"c_d", "0.5"}};

inline Eigen::VectorXd vec(double a, double b) {
  return Eigen::Vector2d(a, b);
}

}  // namespace escape::testing
