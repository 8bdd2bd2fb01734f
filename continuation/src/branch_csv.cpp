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

// The saddle's columns of an equilibrium branch of N degrees of freedom: lambda, omega_p and,
// for N > 2, the other centre frequencies omega_3 .. omega_N.
struct SaddleColumns {
  const SaddleColumn* rates = nullptr;
  int centre_frequencies = 1;
};

void write_points(const Branch& branch, const SaddleColumns& saddle,
                  const std::vector<PointQuantity>& quantities, std::ostream& out) {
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
  if (saddle.rates != nullptr) {
    header.insert(header.end(), {"is_saddle", "lambda", "omega_p"});
    for (int k = 1; k < saddle.centre_frequencies; ++k) {
      header.push_back("omega_" + format_number(k + 2));
    }
  }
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
    if (saddle.rates != nullptr) {
      const std::optional<SaddleRates>& rates = (*saddle.rates)[i];
      out << (rates ? ",1," : ",0,");
      if (rates) out << rates->lambda;
      for (int k = 0; k < saddle.centre_frequencies; ++k) {
        out << ',';
        if (rates) out << rates->omegas[static_cast<std::size_t>(k)];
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
  write_points(branch, {}, {}, out);
}

void write_branch_csv(const EquilibriumBranch& family, std::ostream& out) {
  check_columns(family, "write_branch_csv");
  write_points(family.branch, {&family.saddle, family.centre_frequency_count()}, family.quantities,
               out);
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
