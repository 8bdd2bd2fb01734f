#pragma once
// A registry model with one of its saddles, for the kick tests.

#include <map>
#include <memory>
#include <string>

#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"

namespace escape::testing {

using Settings = std::map<std::string, std::string>;

struct KickCase {
  std::shared_ptr<DynamicalSystem> system;
  Saddle saddle;
};

inline KickCase make_kick_case(const char* model, const Settings& settings, const char* saddle) {
  const ModelEntry& entry = find_model(model);
  const ParameterValues values = entry.resolve(settings);
  KickCase c;
  c.system = entry.make_system(values);
  c.saddle = analyze_saddle(*c.system, find_equilibrium(entry, values, saddle).guess);
  return c;
}

// The rotating damped ball of the paper (omega = 1, c_d = 0.5).
inline const Settings kDampedBall = {{"omega", "1"}, {"c_d", "0.5"}};

inline Eigen::VectorXd vec(double a, double b) {
  return Eigen::Vector2d(a, b);
}

}  // namespace escape::testing
