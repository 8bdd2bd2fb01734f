#pragma once
// The order p of a convergence law error ~ C size^p, fitted by least squares in log-log
// (validation studies: the distance between the nonlinear boundary and the linear trace
// as the energy goes to zero).

#include <string>
#include <vector>

namespace escape {

struct PowerLawFit {
  double order = 0.0;         // p
  double prefactor = 0.0;     // C
  double rms_residual = 0.0;  // of log(error), natural log
  int points = 0;
  // Slopes between consecutive points, log(e_{k+1} / e_k) / log(s_{k+1} / s_k), in the
  // order given: they show whether the asymptotic regime has been reached.
  std::vector<double> local_orders;
};

// Throws std::invalid_argument for fewer than 2 points, sizes of different lengths, a
// value that is not finite and > 0, or all sizes equal.
PowerLawFit fit_power_law(const std::vector<double>& sizes, const std::vector<double>& errors);

}  // namespace escape
