#pragma once
// Nonlinear transit through the neck of a saddle, decided by where the orbit leaves it, in
// any number of degrees of freedom.
//
// The neck is bounded by two sections {xi = -w} (left) and {xi = +w} (right) of the
// saddle's own neck coordinate xi (neck_coordinate.hpp). An orbit started inside the neck on
// the left (xi < 0) transits to the right if, integrated forward, it leaves through the right
// section; it does not transit if it comes back through the left one. Orbits that do neither
// within the time limit, or whose integration fails, are undecided — counted and reported,
// never guessed.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/neck_coordinate.hpp"

namespace escape {

enum class NeckOutcome { kTransitRight, kTransitLeft, kNonTransit, kUndecided };

std::string to_string(NeckOutcome outcome);

struct NeckOptions {
  double half_width = 0.0;  // w > 0, in units of the neck position coordinate
  double time_limit = 0.0;  // 0: 60 / lambda
  // The native DOP853 by default: ~20x less CPU per classification than CVODES Adams at
  // the same tolerance, and as accurate (docs/nonlinear.md "Performance").
  FlowOptions flow = DefaultFlow();

  static FlowOptions DefaultFlow();  // FlowOptions with method = kDop853

  bool IsValid(std::string* error) const;
};

struct NeckResult {
  NeckOutcome outcome = NeckOutcome::kUndecided;
  int start_side = 0;  // -1 left, +1 right of the saddle (sign of xi)
  int exit_side = 0;   // -1 left, +1 right, 0 none
  double exit_time = 0.0;
  FlowStop flow_stop = FlowStop::kIntegratorFailure;
  std::string message;  // why it is undecided
  long steps = 0;
};

class NeckClassifier {
 public:
  // Throws std::invalid_argument for invalid options.
  NeckClassifier(const DynamicalSystem& system, const Saddle& saddle, const NeckOptions& options);

  double neck_coordinate(const Eigen::Ref<const Eigen::VectorXd>& z) const { return xi_(z); }
  double half_width() const { return options_.half_width; }
  double time_limit() const { return time_limit_; }
  // The saddle's real eigenvalue lambda: near the boundary an orbit leaves the neck
  // after ~ -log(distance) / lambda.
  double lambda() const { return lambda_; }

  // Classifies the orbit of the state z (not a displacement). Throws
  // std::invalid_argument if z is outside the neck (|xi| >= w), not finite or not of size 2N.
  NeckResult classify(const Eigen::Ref<const Eigen::VectorXd>& z) const;
  // The same with another time limit (> 0), e.g. to retry an undecided orbit.
  NeckResult classify(const Eigen::Ref<const Eigen::VectorXd>& z, double time_limit) const;

  // A signed, continuous measure of how far the orbit is from the transit boundary:
  // +exp(-lambda T) for a transit, -exp(-lambda T) for a non-transit, with T the exit
  // time; 0 for an undecided orbit. Close to the boundary it is proportional to the
  // orbit's unstable component (the exit time grows like -log|component| / lambda), so
  // it changes sign there like a smooth function with a kink (the slopes on the two
  // sides differ by the neck's asymmetry), which lets root finders converge fast.
  double transit_indicator(const NeckResult& result) const;

 private:
  NeckClassifier(const DynamicalSystem& system, NeckCoordinate xi, double lambda,
                 const NeckOptions& options);

  const DynamicalSystem& system_;
  NeckCoordinate xi_;
  NeckOptions options_;
  double time_limit_;
  double lambda_;
  std::vector<FlowEvent> events_;  // the two bounding sections
};

// Neck options whose bounding sections contain a section's linear trace: half width =
// factor x the largest |xi| over the trace's states (displacements from the saddle, 2N
// entries), so that orbits starting on the section begin inside the neck. Throws
// std::invalid_argument for an empty trace, a trace on xi = 0 or a factor <= 1. States:
// std::vector of State or VectorXd.
template <class States>
NeckOptions neck_containing(const Saddle& saddle, const States& trace_states, double factor = 5.0);

}  // namespace escape
