#pragma once
// "(v0, v1, ...)" with every entry in shortest round-trip form (format_number), for the
// messages and reports of the kick searches.

#include <Eigen/Core>
#include <string>

#include "escape/core/format.hpp"

namespace escape {

inline std::string format_vector(const Eigen::VectorXd& v) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_number(v[i]);
  return out + ")";
}

}  // namespace escape
