#pragma once
// CSV tables of a branch, with a header line; numbers with 17 significant digits (they
// read back to the same doubles), empty cells for values a point does not have.
//
// Points: index, <parameter>, <state names>, residual, newton_iterations, step_size,
//   t_<parameter>, t_<state names>, and with a stability callback unstable_count,
//   eig<k>_re, eig<k>_im (k = 0 ..); for an equilibrium branch also is_saddle, lambda,
//   omega_p (the first centre frequency), for N > 2 degrees of freedom omega_3 .. omega_N,
//   and one column per PointQuantity (its name).
// Special points: type, step, <parameter>, <state names>, located, arclength_bracket,
//   unstable_before, unstable_after.

#include <filesystem>
#include <ostream>

#include "escape/continuation/branch.hpp"
#include "escape/continuation/equilibrium_family.hpp"

namespace escape {

void write_branch_csv(const Branch& branch, std::ostream& out);
void write_branch_csv(const EquilibriumBranch& family, std::ostream& out);
void write_special_points_csv(const Branch& branch, std::ostream& out);

// File versions; throw std::runtime_error if the file cannot be written.
void write_branch_csv(const Branch& branch, const std::filesystem::path& path);
void write_branch_csv(const EquilibriumBranch& family, const std::filesystem::path& path);
void write_special_points_csv(const Branch& branch, const std::filesystem::path& path);

}  // namespace escape
