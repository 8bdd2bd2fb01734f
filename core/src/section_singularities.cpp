#include "escape/core/section_singularities.hpp"

#include <algorithm>
#include <limits>

#include "escape/core/format.hpp"

namespace escape {

std::vector<SingularityNearSection> singularities_near_section(
    const ModelEntry& model, const ParameterValues& values, const std::string& spec,
    const std::vector<Eigen::VectorXd>& trace_states) {
  std::vector<SingularityNearSection> near;
  if (!model.singularities || trace_states.empty()) return near;
  const int n = model.degrees_of_freedom;
  Eigen::VectorXd centre = Eigen::VectorXd::Zero(n);
  for (const Eigen::VectorXd& z : trace_states) centre += z.head(n);
  centre /= static_cast<double>(trace_states.size());
  double reach = 0.0;
  for (const Eigen::VectorXd& z : trace_states)
    reach = std::max(reach, (z.head(n) - centre).norm());
  for (const NamedPosition& singular : model.singularities(values)) {
    double distance = std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& z : trace_states) {
      distance = std::min(distance, (z.head(n) - singular.position).norm());
    }
    if (!(distance <= 2.0 * reach)) continue;
    std::string at;
    for (int i = 0; i < n; ++i) {
      if (i > 0) at += ", ";
      at += model.coordinate_names[static_cast<std::size_t>(i)];
      at += " = ";
      at += format_number(singular.position[i]);
    }
    SingularityNearSection s{singular.name, singular.position, distance, reach, {}};
    s.message = "the section " + spec + " passes " + format_number(distance) + " from " +
                singular.name + " (" + at + "), within twice the trace's reach " +
                format_number(reach) + ": orbits started on it pass by a singularity of H, " +
                "where they cannot be integrated; choose a section farther from it";
    near.push_back(std::move(s));
  }
  return near;
}

}  // namespace escape
