#pragma once
// The linear transition boundary of an N-DOF index-1 saddle traced on a section: the set
//   {l . dz = 0} intersected with {H2(dz) = h} and {dz_f = d}
// (l the transit functional: the normal-form q1 of a conservative saddle, the tube; the left
// eigenvector n of A = M + D for beta1 of a damped one, the ellipsoid), a (2N-3)-dimensional
// ellipsoid in the 2N-2 free coordinates of the section: the other positions and their
// momenta (the fixed position's momentum is closed by the energy). For N = 2 it is the ellipse
// of LinearTransitionBoundary::trace.
//
// On the section and on {l . dz = 0} the closed momentum is affine in the free coordinates,
// dz = offset + map x, and H2 = h becomes x^T Q x / 2 + b . x + c0 = 0 with Q = map^T Hess
// map: an ellipsoid when Q is positive definite (hyper_ellipsoid.hpp). Inside it (level < 1)
// the states of energy h moving towards the saddle transit; outside they do not.
//
//   const SymplecticNormalForm nf = symplectic_normal_form(M, D);
//   const SectionTrace t = linear_section_trace(hessian, M + D, transit_functional(nf),
//                                                /*fixed=*/0, /*displacement=*/-0.02, h);
//   t.ellipsoid.center, t.ellipsoid.semi_axes, t.ellipsoid.axes, t.ellipsoid.volume()

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape {

struct SectionTrace {
  bool empty = true;       // no transit through the section at this energy
  std::string reason;      // why, when empty
  int fixed = 0;           // the fixed position coordinate f
  int closed = 0;          // its momentum, N + f, closed by the energy
  std::vector<int> free;   // the free coordinates (indices of dz): positions, then momenta
  Eigen::VectorXd offset;  // dz = offset + map x on the section and {l . dz = 0}
  Eigen::MatrixXd map;
  HyperEllipsoid ellipsoid;  // in the free coordinates (valid when !empty)
  // Fraction of `samples` surface points whose velocity A dz crosses the section towards the
  // saddle (1 for a transverse section on the approach side).
  double toward_saddle_fraction = 0.0;

  Eigen::VectorXd displacement(const Eigen::VectorXd& x) const { return offset + map * x; }
};

// The transit functional l of a saddle: the normal-form q1 (row 0 of C^-1) without damping,
// the left eigenvector n of beta1 with it.
Eigen::VectorXd transit_functional(const SymplecticNormalForm& normal_form);

// Whether a section in the position coordinate `fixed` cuts the transit boundary of this
// functional: the boundary must involve the momentum the energy closes on the section.
bool section_cuts_transit(const Eigen::VectorXd& functional, int fixed);
// Why it does not, naming the coordinate and its momentum by coordinate_names (q1..qN,
// p1..pN; empty: "q<fixed + 1>"): the message of the refusal.
std::string section_not_cutting_transit(int fixed,
                                        const std::vector<std::string>& coordinate_names);

// Throws std::invalid_argument for sizes that disagree, a fixed coordinate outside
// [0, N), an energy that is not a finite number > 0, samples outside 3 .. kMaxSamplePoints,
// a functional with no component along the closed momentum, an H2 that is not positive
// definite on the trace's hyperplane, or a trace with a number that is not finite (an energy
// too large or too small for the model's scale; linear_geometry_inputs.hpp), naming the energy.
SectionTrace linear_section_trace(const Eigen::MatrixXd& hessian, const Eigen::MatrixXd& A,
                                  const Eigen::VectorXd& functional, int fixed, double displacement,
                                  double energy, int samples = 256);

// `count` points on the trace (HyperEllipsoid::sample), none when it is empty. Throws
// std::invalid_argument "points must be >= 3, got N" unless 3 <= count <= kMaxSamplePoints.
std::vector<Eigen::VectorXd> trace_points(const SectionTrace& trace, int count);

// The displacement on the section with free coordinates x (ordered as SectionTrace::free)
// whose closed momentum solves H2 = h on the branch moving towards the saddle (for a section
// through the saddle: towards increasing values of the fixed coordinate); nothing where no
// real root moves that way. Throws std::invalid_argument when H2 is not convex in the closed
// momentum or the sizes disagree.
std::optional<Eigen::VectorXd> close_linear_energy(const Eigen::MatrixXd& hessian,
                                                   const Eigen::MatrixXd& A, int fixed,
                                                   double displacement, const Eigen::VectorXd& x,
                                                   double energy);

}  // namespace escape
