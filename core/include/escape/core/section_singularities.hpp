#pragma once
// The singular points of a model (model_description.hpp: the three-body problems' primaries)
// that a section's trace comes close to. Orbits started on such a trace pass by the
// singularity, where H and the flow are not defined: the linear trace is still what it is,
// but a nonlinear boundary there fails ray by ray with undecided orbits or integration
// errors. A section through a primary (x = 1 - mu in the three-body problems) is the case
// this names, instead of letting the failures speak for it.
//
// "Close" is on the trace's own scale: a singular point no farther from the nearest start
// position on the trace than twice the trace's reach in positions (the largest distance of
// its positions from their centre).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "escape/core/model_registry.hpp"

namespace escape {

struct SingularityNearSection {
  std::string name;          // as the model names it ("the primary m2")
  Eigen::VectorXd position;  // N positions
  double distance = 0.0;     // to the nearest position of the trace
  double reach = 0.0;        // of the trace in positions
  std::string message;       // the warning, naming the section, the point and the distances
};

// `trace_states` are full states (2N, absolute) on the section `spec`; none: nothing is near.
std::vector<SingularityNearSection> singularities_near_section(
    const ModelEntry& model, const ParameterValues& values, const std::string& spec,
    const std::vector<Eigen::VectorXd>& trace_states);

}  // namespace escape
