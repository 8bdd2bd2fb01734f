#include "escape/continuation/corrector.hpp"

#include <cmath>
#include <sstream>

#include "escape/core/format.hpp"

namespace escape {

bool CorrectorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(residual_tolerance > 0.0) || !std::isfinite(residual_tolerance)) {
    std::ostringstream out;
    out << "corrector.residual_tolerance (" << residual_tolerance
        << ") must be positive and finite";
    return fail(out.str());
  }
  if (max_iterations < 1) {
    return fail("corrector.max_iterations (" + format_number(max_iterations) + ") must be >= 1");
  }
  return true;
}

std::string to_string(CorrectionStop stop) {
  switch (stop) {
    case CorrectionStop::kConverged:
      return "converged";
    case CorrectionStop::kEvaluationFailed:
      return "evaluation failed";
    case CorrectionStop::kSingular:
      return "singular";
    case CorrectionStop::kNotFinite:
      return "not finite";
    case CorrectionStop::kMaxIterations:
      return "max iterations";
  }
  return "unknown";
}

}  // namespace escape
