#pragma once
// JSON of a branch, in the conventions of the command-line tool (keys in insertion order,
// complex numbers as [re, im], non-finite numbers as null):
//
// { "parameter_name": "p", "state_names": ["u"],
//   "summary": {"stop_reason": "target reached", "message": ..., "corrector": "newton",
//               "steps": .., "rejected_steps": .., "newton_iterations": ..,
//               "special_points": .., "max_residual": .., "arclength": ..,
//               "final_step_size": .., "wall_time_seconds": ..},
//   "points": [{"index": 0, "p": -1.0, "state": [..], "residual": ..,
//               "newton_iterations": .., "step_size": .., "tangent": [..],
//               (stability callback only:) "eigenvalues": [[re, im], ..],
//               "unstable_count": .., "stable": true,
//               (equilibrium branch only:) "saddle": {"lambda": .., "omega_p": ..,
//               (N > 2 degrees of freedom only:) "omegas": [omega_2, .., omega_N]} | null,
//               and per PointQuantity "<name>": value | null}],
//   "special_points": [{"type": "fold", "p": .., "state": [..], "step": .., "located": ..,
//                       "arclength_bracket": .., (stability changes only:)
//                       "unstable_before": .., "unstable_after": .., "eigenvalues": ..}] }
//
// The parameter appears under its own name, so it must not be one of the other keys of a
// point (continue_branch rejects such names).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "escape/continuation/branch.hpp"
#include "escape/continuation/equilibrium_family.hpp"

namespace escape {

nlohmann::ordered_json branch_to_json(const Branch& branch);
nlohmann::ordered_json branch_to_json(const EquilibriumBranch& family);

// Indented by two spaces. The file versions throw std::runtime_error if the file cannot
// be written.
void write_branch_json(const Branch& branch, std::ostream& out);
void write_branch_json(const EquilibriumBranch& family, std::ostream& out);
void write_branch_json(const Branch& branch, const std::filesystem::path& path);
void write_branch_json(const EquilibriumBranch& family, const std::filesystem::path& path);

}  // namespace escape
