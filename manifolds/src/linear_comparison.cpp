#include "escape/manifolds/linear_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace escape {

using Eigen::VectorXd;

LinearComparison compare_with_linear(const TransitBoundary& boundary) {
  std::vector<VectorXd> nonlinear, linear;
  LinearComparison c;
  double sum_sq = 0.0, sum_rel_sq = 0.0, sum_power = 0.0;
  const int n = boundary.reference.dimension();
  for (const BoundaryPoint& p : boundary.points) {
    if (!p.ok) continue;
    const VectorXd lin = boundary.linear_point(p.direction);
    const double radial = (p.point - lin).norm();
    const double relative = std::abs(p.radius - 1.0);
    c.max_radial_error = std::max(c.max_radial_error, radial);
    c.max_relative_error = std::max(c.max_relative_error, relative);
    sum_sq += radial * radial;
    sum_rel_sq += relative * relative;
    sum_power += std::pow(p.radius, n);
    nonlinear.push_back(p.point);
    linear.push_back(lin);
  }
  c.points = static_cast<int>(nonlinear.size());
  if (c.points == 0) throw std::invalid_argument("compare_with_linear: no ray succeeded");
  c.rms_radial_error = std::sqrt(sum_sq / c.points);
  c.rms_relative_error = std::sqrt(sum_rel_sq / c.points);
  // Directed distances both ways, by all pairs.
  auto directed = [](const std::vector<VectorXd>& from, const std::vector<VectorXd>& to) {
    double worst = 0.0;
    for (const VectorXd& a : from) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const VectorXd& b : to) nearest = std::min(nearest, (a - b).squaredNorm());
      worst = std::max(worst, nearest);
    }
    return std::sqrt(worst);
  };
  c.hausdorff = std::max(directed(nonlinear, linear), directed(linear, nonlinear));
  c.volume_linear = boundary.reference.volume();
  c.volume_ratio = sum_power / c.points;
  c.volume_nonlinear = c.volume_linear * c.volume_ratio;
  return c;
}

nlohmann::ordered_json comparison_to_json(const LinearComparison& c) {
  return {{"points", c.points},
          {"max_radial_error", c.max_radial_error},
          {"rms_radial_error", c.rms_radial_error},
          {"max_relative_error", c.max_relative_error},
          {"rms_relative_error", c.rms_relative_error},
          {"hausdorff", c.hausdorff},
          {"volume_nonlinear", c.volume_nonlinear},
          {"volume_linear", c.volume_linear},
          {"volume_ratio", c.volume_ratio}};
}

}  // namespace escape
