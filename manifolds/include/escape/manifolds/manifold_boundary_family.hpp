#pragma once
// The stable-manifold boundary W^s ∩ {E = h} ∩ section as a one-parameter family: in the
// energy h, or in a parameter of the model (a damping c_h, which moves the saddle and its
// linearization). Natural-parameter continuation of stable_manifold_boundary:
//
//   - members are computed at the requested parameter values, in order; each starts its
//     scalar Newton iteration from the start point (b, s) of the previous member(s) (linear
//     extrapolation from the last two), so the curve is followed rather than found again
//     from the linear predictor;
//   - where a member fails (no closed boundary, no linear trace, or the model cannot be
//     built), the step to it is halved: members at intermediate values are added until
//     the target is reached, or the step falls below min_step and the family stops there;
//   - optionally, past the last value, the family is continued towards `beyond` with
//     growing steps until a member fails, and that failure is bracketed to min_step: the
//     parameter at which the boundary on the section stops existing (for the method: the
//     transit region vanishes, or its linear reference does first; the reason says which).
//
// The builder makes the transit problem of one parameter value; the reference of each
// member's rays is its own linear trace.

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "escape/manifolds/stable_manifold_boundary.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace escape {

// Builds the problem at one parameter value; may throw std::invalid_argument (reported as
// that member's failure).
using ManifoldFamilyBuilder = std::function<TransitProblem(double parameter)>;

struct ManifoldFamilyOptions {
  ManifoldBoundaryOptions boundary;
  std::vector<double> parameters;  // members, a strictly monotone sequence (at least one)
  // Continue past the last parameter towards this value until a member fails (NaN: off).
  double beyond = std::numeric_limits<double>::quiet_NaN();
  double min_step = 1e-4;  // absolute, in the parameter
  int max_members = 400;   // accepted and failed attempts together

  bool IsValid(std::string* error) const;
};

struct ManifoldFamilyMember {
  double parameter = 0.0;
  bool requested = false;  // one of options.parameters (else an intermediate or beyond step)
  Ellipse2 reference;      // the member's linear trace
  double linear_area = 0.0;
  // Area inside the boundary, in section coordinates: the trapezoidal rule of r^2 / 2 over
  // the equally spaced rays (spectrally accurate for a smooth star-shaped curve).
  double area = 0.0;
  TransitBoundary boundary;  // method kManifold
};

// Why the family ended.
enum class ManifoldFamilyStop {
  kCompleted,          // every requested member, and no `beyond`
  kReachedBeyond,      // continued to `beyond` without a failure
  kBoundaryEnds,       // past the requested members, a failure bracketed to min_step
  kStoppedShort,       // a requested member could not be reached (bracketed to min_step)
  kFirstMemberFailed,  // nothing to continue from
  kMaxMembers,         // max_members attempts
};

std::string to_string(ManifoldFamilyStop stop);

struct ManifoldFamilySummary {
  int members = 0;          // accepted
  int failed_attempts = 0;  // members that failed (steps halved)
  int warm_starts = 0;      // members whose start came from the previous members
  bool completed = false;   // every requested parameter has a member
  ManifoldFamilyStop stop = ManifoldFamilyStop::kFirstMemberFailed;
  std::string message;  // why the continuation ended, in words
  // With `beyond`: the last parameter with a boundary and the first without (bracket of
  // width <= min_step), and that failure's reason.
  double last_ok = std::numeric_limits<double>::quiet_NaN();
  double first_failed = std::numeric_limits<double>::quiet_NaN();
  std::string failure;
  long integrations = 0;  // variational shots over all members and attempts
  double wall_seconds = 0.0;

  std::string BriefReport() const;
};

struct ManifoldFamily {
  std::vector<ManifoldFamilyMember> members;
  ManifoldFamilySummary summary;
};

// Throws std::invalid_argument for invalid options.
ManifoldFamily continue_manifold_boundary(const ManifoldFamilyBuilder& builder,
                                          const ManifoldFamilyOptions& options);

}  // namespace escape
