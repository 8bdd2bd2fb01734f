#include "escape/continuation/branch_csv.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/format.hpp"

namespace escape {
namespace {

using SaddleColumn = std::vector<std::optional<SaddleRates>>;

void check_sizes(const EquilibriumBranch& family) {
  const std::size_t n = family.branch.points.size();
  for (const PointQuantity& q : family.quantities) {
    if (q.values.size() != n) {
      throw std::invalid_argument("write_branch_csv: quantity '" + q.name + "' has " +
                                  format_number(q.values.size()) + " values for " +
                                  format_number(n) + " points");
    }
  }
}

std::ofstream open(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open " + path.string() + " for writing");
  return out;
}

void finish(std::ofstream& out, const std::filesystem::path& path) {
  out.flush();
  if (!out) throw std::runtime_error("writing " + path.string() + " failed");
}

void write_header(std::ostream& out, const std::vector<std::string>& header) {
  for (std::size_t i = 0; i < header.size(); ++i) out << (i == 0 ? "" : ",") << header[i];
  out << '\n';
}

void write_points(const Branch& branch, const SaddleColumn* saddle,
                  const std::vector<PointQuantity>& quantities, std::ostream& out) {
  if (saddle != nullptr && saddle->size() != branch.points.size()) {
    throw std::invalid_argument("write_branch_csv: " + format_number(saddle->size()) +
                                " saddle entries for " + format_number(branch.points.size()) +
                                " points");
  }
  const bool stability = std::any_of(branch.points.begin(), branch.points.end(),
                                     [](const BranchPoint& p) { return p.unstable_count; });
  Eigen::Index eigenvalues = 0;
  for (const BranchPoint& p : branch.points) {
    eigenvalues = std::max(eigenvalues, p.eigenvalues.size());
  }

  std::vector<std::string> header{"index", branch.parameter_name};
  header.insert(header.end(), branch.state_names.begin(), branch.state_names.end());
  header.insert(header.end(), {"residual", "newton_iterations", "step_size"});
  header.push_back("t_" + branch.parameter_name);
  for (const std::string& name : branch.state_names) header.push_back("t_" + name);
  if (stability) {
    header.push_back("unstable_count");
    for (Eigen::Index k = 0; k < eigenvalues; ++k) {
      header.push_back("eig" + format_number(k) + "_re");
      header.push_back("eig" + format_number(k) + "_im");
    }
  }
  if (saddle != nullptr) header.insert(header.end(), {"is_saddle", "lambda", "omega_p"});
  for (const PointQuantity& q : quantities) header.push_back(q.name);
  write_header(out, header);

  out.precision(std::numeric_limits<double>::max_digits10);
  for (std::size_t i = 0; i < branch.points.size(); ++i) {
    const BranchPoint& p = branch.points[i];
    const Eigen::Index n = p.state.size();
    out << i << ',' << p.parameter;
    for (Eigen::Index j = 0; j < n; ++j) out << ',' << p.state(j);
    out << ',' << p.residual << ',' << p.newton_iterations << ',' << p.step_size << ','
        << p.tangent(n);
    for (Eigen::Index j = 0; j < n; ++j) out << ',' << p.tangent(j);
    if (stability) {
      out << ',';
      if (p.unstable_count) out << *p.unstable_count;
      for (Eigen::Index k = 0; k < eigenvalues; ++k) {
        if (k < p.eigenvalues.size()) {
          out << ',' << p.eigenvalues(k).real() << ',' << p.eigenvalues(k).imag();
        } else {
          out << ",,";
        }
      }
    }
    if (saddle != nullptr) {
      const std::optional<SaddleRates>& rates = (*saddle)[i];
      if (rates) {
        out << ",1," << rates->lambda << ',' << rates->omega_p;
      } else {
        out << ",0,,";
      }
    }
    for (const PointQuantity& q : quantities) {
      out << ',';
      if (q.values[i]) out << *q.values[i];
    }
    out << '\n';
  }
}

}  // namespace

void write_branch_csv(const Branch& branch, std::ostream& out) {
  write_points(branch, nullptr, {}, out);
}

void write_branch_csv(const EquilibriumBranch& family, std::ostream& out) {
  check_sizes(family);
  write_points(family.branch, &family.saddle, family.quantities, out);
}

void write_special_points_csv(const Branch& branch, std::ostream& out) {
  std::vector<std::string> header{"type", "step", branch.parameter_name};
  header.insert(header.end(), branch.state_names.begin(), branch.state_names.end());
  header.insert(header.end(),
                {"located", "arclength_bracket", "unstable_before", "unstable_after"});
  write_header(out, header);
  out.precision(std::numeric_limits<double>::max_digits10);
  for (const SpecialPoint& p : branch.special_points) {
    out << to_string(p.type) << ',' << p.step << ',' << p.parameter;
    for (Eigen::Index j = 0; j < p.state.size(); ++j) out << ',' << p.state(j);
    out << ',' << (p.located ? 1 : 0) << ',' << p.arclength_bracket << ',';
    if (p.unstable_before) out << *p.unstable_before;
    out << ',';
    if (p.unstable_after) out << *p.unstable_after;
    out << '\n';
  }
}

void write_branch_csv(const Branch& branch, const std::filesystem::path& path) {
  std::ofstream out = open(path);
  write_branch_csv(branch, out);
  finish(out, path);
}

void write_branch_csv(const EquilibriumBranch& family, const std::filesystem::path& path) {
  std::ofstream out = open(path);
  write_branch_csv(family, out);
  finish(out, path);
}

void write_special_points_csv(const Branch& branch, const std::filesystem::path& path) {
  std::ofstream out = open(path);
  write_special_points_csv(branch, out);
  finish(out, path);
}

}  // namespace escape
