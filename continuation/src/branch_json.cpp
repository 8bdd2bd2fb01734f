#include "escape/continuation/branch_json.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

#include "escape/core/format.hpp"

namespace escape {
namespace {

using Json = nlohmann::ordered_json;

Json vector_json(const Eigen::VectorXd& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

Json complex_json(const Eigen::VectorXcd& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back({v(i).real(), v(i).imag()});
  return out;
}

Json summary_json(const ContinuationSummary& s) {
  Json out = Json::object();
  out["stop_reason"] = to_string(s.stop_reason);
  out["message"] = s.message;
  out["corrector"] = s.corrector;
  out["steps"] = s.steps;
  out["rejected_steps"] = s.rejected_steps;
  out["newton_iterations"] = s.newton_iterations;
  out["special_points"] = s.special_points;
  out["max_residual"] = s.max_residual;
  out["arclength"] = s.arclength;
  out["final_step_size"] = s.final_step_size;
  out["wall_time_seconds"] = s.wall_time_seconds;
  return out;
}

Json point_json(const BranchPoint& p, std::size_t index, const std::string& parameter_name) {
  Json out = Json::object();
  out["index"] = index;
  out[parameter_name] = p.parameter;
  out["state"] = vector_json(p.state);
  out["residual"] = p.residual;
  out["newton_iterations"] = p.newton_iterations;
  out["step_size"] = p.step_size;
  out["tangent"] = vector_json(p.tangent);
  if (p.unstable_count) {
    out["eigenvalues"] = complex_json(p.eigenvalues);
    out["unstable_count"] = *p.unstable_count;
    out["stable"] = *p.unstable_count == 0;
  }
  return out;
}

Json special_json(const SpecialPoint& p, const std::string& parameter_name) {
  Json out = Json::object();
  out["type"] = to_string(p.type);
  out[parameter_name] = p.parameter;
  out["state"] = vector_json(p.state);
  out["step"] = p.step;
  out["located"] = p.located;
  out["arclength_bracket"] = p.arclength_bracket;
  if (p.unstable_before && p.unstable_after) {
    out["unstable_before"] = *p.unstable_before;
    out["unstable_after"] = *p.unstable_after;
    out["eigenvalues"] = complex_json(p.eigenvalues);
  }
  return out;
}

void write(const Json& json, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open " + path.string() + " for writing");
  out << json.dump(2) << '\n';
  out.flush();
  if (!out) throw std::runtime_error("writing " + path.string() + " failed");
}

}  // namespace

Json branch_to_json(const Branch& branch) {
  Json out = Json::object();
  out["parameter_name"] = branch.parameter_name;
  out["state_names"] = branch.state_names;
  out["summary"] = summary_json(branch.summary);
  Json points = Json::array();
  for (std::size_t i = 0; i < branch.points.size(); ++i) {
    points.push_back(point_json(branch.points[i], i, branch.parameter_name));
  }
  out["points"] = std::move(points);
  Json special = Json::array();
  for (const SpecialPoint& p : branch.special_points) {
    special.push_back(special_json(p, branch.parameter_name));
  }
  out["special_points"] = std::move(special);
  return out;
}

Json branch_to_json(const EquilibriumBranch& family) {
  check_columns(family, "branch_to_json");
  Json out = branch_to_json(family.branch);
  // All centre frequencies only where there are more than omega_p.
  const bool omegas = family.centre_frequency_count() > 1;
  for (std::size_t i = 0; i < family.saddle.size(); ++i) {
    const std::optional<SaddleRates>& rates = family.saddle[i];
    Json saddle(nullptr);
    if (rates) {
      saddle = Json{{"lambda", rates->lambda}, {"omega_p", rates->omega_p()}};
      if (omegas) saddle["omegas"] = rates->omegas;
    }
    out["points"][i]["saddle"] = std::move(saddle);
  }
  for (const PointQuantity& q : family.quantities) {
    for (std::size_t i = 0; i < q.values.size(); ++i) {
      Json& point = out["points"][i];
      if (point.contains(q.name)) {
        throw std::invalid_argument("branch_to_json: quantity name '" + q.name +
                                    "' is already a key of a point");
      }
      point[q.name] = q.values[i] ? Json(*q.values[i]) : Json(nullptr);
    }
  }
  return out;
}

void write_branch_json(const Branch& branch, std::ostream& out) {
  out << branch_to_json(branch).dump(2) << '\n';
}

void write_branch_json(const EquilibriumBranch& family, std::ostream& out) {
  out << branch_to_json(family).dump(2) << '\n';
}

void write_branch_json(const Branch& branch, const std::filesystem::path& path) {
  write(branch_to_json(branch), path);
}

void write_branch_json(const EquilibriumBranch& family, const std::filesystem::path& path) {
  write(branch_to_json(family), path);
}

}  // namespace escape
