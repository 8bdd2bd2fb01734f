#pragma once
// The saddle's own neck coordinate xi(z) = l . (z - z*), with l = (row q1 - row p1) of C^-1
// scaled so that d xi / d q_neck = 1 (q_neck = position 0, the normal form's default neck
// coordinate): the paper's q1 - p1 (proportional to qbar1 for the stationary ball), which
// follows a tilted neck (rotating frames, shifted equilibria, imperfect arches), in any number
// of degrees of freedom. Its sign tells the side of the neck a state is on; the neck
// classifier bounds the neck by {xi = -w} and {xi = +w}.

#include <Eigen/Core>
#include <vector>

#include "escape/core/saddle.hpp"

namespace escape {

class NeckCoordinate {
 public:
  // Throw std::invalid_argument if the normal form's neck direction has no q_neck part.
  explicit NeckCoordinate(const Saddle& saddle);

  double operator()(const Eigen::Ref<const Eigen::VectorXd>& z) const {
    return functional_.dot(z - equilibrium_);
  }
  const Eigen::VectorXd& functional() const { return functional_; }
  const Eigen::VectorXd& equilibrium() const { return equilibrium_; }

 private:
  NeckCoordinate(Eigen::VectorXd equilibrium, const Eigen::MatrixXd& C_inverse);

  Eigen::VectorXd equilibrium_;
  Eigen::VectorXd functional_;
};

// The range of xi over a set of states.
struct NeckReach {
  double min = 0.0;
  double max = 0.0;

  double extent() const;                                   // max |xi|
  bool crosses() const { return min < 0.0 && max > 0.0; }  // both sides of xi = 0
};

// Throws std::invalid_argument for no states. States: std::vector of State or VectorXd.
template <class States>
NeckReach neck_reach(const NeckCoordinate& xi, const States& states);

}  // namespace escape
