#include "escape/manifolds/power_law_fit.hpp"

#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"

namespace escape {

PowerLawFit fit_power_law(const std::vector<double>& sizes, const std::vector<double>& errors) {
  if (sizes.size() != errors.size()) {
    throw std::invalid_argument("fit_power_law: " + format_number(sizes.size()) + " sizes but " +
                                format_number(errors.size()) + " errors");
  }
  const std::size_t n = sizes.size();
  if (n < 2) {
    throw std::invalid_argument("fit_power_law: needs at least 2 points, got " + format_number(n));
  }
  std::vector<double> x(n), y(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (double v : {sizes[k], errors[k]}) {
      if (!std::isfinite(v) || !(v > 0.0)) {
        throw std::invalid_argument("fit_power_law: point " + format_number(k) +
                                    " has a value that is not finite and > 0: " + format_number(v));
      }
    }
    x[k] = std::log(sizes[k]);
    y[k] = std::log(errors[k]);
  }
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < n; ++k) mx += x[k] / n, my += y[k] / n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("fit_power_law: all sizes are equal");
  PowerLawFit fit;
  fit.points = static_cast<int>(n);
  fit.order = sxy / sxx;
  const double intercept = my - fit.order * mx;
  fit.prefactor = std::exp(intercept);
  double ss = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = y[k] - (intercept + fit.order * x[k]);
    ss += r * r;
  }
  fit.rms_residual = std::sqrt(ss / n);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    fit.local_orders.push_back((y[k + 1] - y[k]) / (x[k + 1] - x[k]));
  }
  return fit;
}

}  // namespace escape
