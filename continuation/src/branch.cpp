#include "escape/continuation/branch.hpp"

#include <sstream>

namespace escape {

std::string to_string(SpecialPointType type) {
  switch (type) {
    case SpecialPointType::kFold:
      return "fold";
    case SpecialPointType::kHopf:
      return "hopf";
    case SpecialPointType::kBranchSaddleNode:
      return "branch/saddle-node";
    case SpecialPointType::kStabilityChange:
      return "stability change";
  }
  return "unknown";
}

std::string to_string(ContinuationStopReason reason) {
  switch (reason) {
    case ContinuationStopReason::kTargetReached:
      return "target reached";
    case ContinuationStopReason::kClosedLoop:
      return "closed loop";
    case ContinuationStopReason::kMaxSteps:
      return "max steps";
    case ContinuationStopReason::kStepSizeBelowMinimum:
      return "step size below minimum";
    case ContinuationStopReason::kCorrectorFailed:
      return "corrector failed";
    case ContinuationStopReason::kParameterLeftBounds:
      return "parameter left bounds";
    case ContinuationStopReason::kParameterRangeEnd:
      return "parameter range end";
  }
  return "unknown";
}

std::string ContinuationSummary::BriefReport() const {
  std::ostringstream out;
  out.precision(3);
  out << "continuation (" << corrector << "): " << to_string(stop_reason) << " after " << steps
      << " steps (" << rejected_steps << " rejected), " << newton_iterations
      << " corrector iterations, " << special_points << " special points, max residual "
      << std::scientific << max_residual << ", arclength " << std::defaultfloat << arclength << ", "
      << wall_time_seconds << " s";
  if (!message.empty()) out << ": " << message;
  return out.str();
}

}  // namespace escape
