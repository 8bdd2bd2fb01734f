#include "escape/manifolds/power_law_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace escape {
namespace {

TEST(PowerLawFit, RecoversAnExactLaw) {
  const std::vector<double> s = {1.0, 0.5, 0.25, 0.1};
  std::vector<double> e;
  for (double x : s) e.push_back(3.0 * std::pow(x, 1.7));
  const PowerLawFit fit = fit_power_law(s, e);
  EXPECT_NEAR(fit.order, 1.7, 1e-12);
  EXPECT_NEAR(fit.prefactor, 3.0, 1e-12);
  EXPECT_NEAR(fit.rms_residual, 0.0, 1e-12);
  ASSERT_EQ(fit.local_orders.size(), 3u);
  for (double p : fit.local_orders) EXPECT_NEAR(p, 1.7, 1e-12);
}

TEST(PowerLawFit, IsTheLeastSquaresLineInLogLog) {
  // log e = 2 log s + noise (+0.1, -0.1, +0.1, -0.1 at log s = 0, 1, 2, 3): slope
  // sum((x - 1.5)(y - ybar)) / sum((x - 1.5)^2) with y = 2x + n.
  const std::vector<double> x = {0.0, 1.0, 2.0, 3.0}, n = {0.1, -0.1, 0.1, -0.1};
  std::vector<double> s, e;
  for (std::size_t k = 0; k < x.size(); ++k) {
    s.push_back(std::exp(x[k]));
    e.push_back(std::exp(2.0 * x[k] + n[k]));
  }
  const PowerLawFit fit = fit_power_law(s, e);
  // sum (x - 1.5) n = (-1.5)(0.1) + (-0.5)(-0.1) + 0.5(0.1) + 1.5(-0.1) = -0.2; sxx = 5.
  EXPECT_NEAR(fit.order, 2.0 - 0.2 / 5.0, 1e-12);
  EXPECT_GT(fit.rms_residual, 0.05);
}

TEST(PowerLawFit, RejectsBadInput) {
  EXPECT_THROW(fit_power_law({1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fit_power_law({1.0, 2.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fit_power_law({1.0, 2.0}, {1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(fit_power_law({1.0, NAN}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(fit_power_law({2.0, 2.0}, {1.0, 2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace escape
