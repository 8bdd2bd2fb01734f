#pragma once
// The symplectic normal form of an index-1 saddle (Zhong & Ross, section 2 and the
// appendix), computed generically from a TwoDofLinearization.
//
// In normal-form coordinates z = (q1, q2, p1, p2), zbar = C z with C^T J C = J, the
// conservative part is H2 = lambda q1 p1 + omega_p / 2 (q2^2 + p2^2), i.e.
//   Lambda = C^-1 M C = [[lambda, 0, 0, 0], [0, 0, 0, omega_p], [0, 0, -lambda, 0],
//                        [0, -omega_p, 0, 0]],
// and the damping becomes Delta = C^-1 D C. The saddle and center planes are uncoupled
// when the entries of Delta linking (q1, p1) with (q2, p2) vanish.
//
// Orientation and scaling (see docs/theory.md): the columns of C are
// (u+/s1, u/s2, u-/s1, v/s2) with u+- unit eigenvectors of +-lambda, u + i v the
// eigenvector of +i omega_p, s1 = sqrt(u+^T J u-), s2 = sqrt(u^T J v). Signs: u+ has a
// positive component along the neck coordinate (so q1 > 0 escapes to the "right"),
// u+^T J u- > 0, and the phase of u + i v makes its component along the other position
// coordinate real and positive. These reproduce the paper's matrices.

#include <array>
#include <complex>
#include <string>

#include "escape/core/linearization.hpp"
#include "escape/core/types.hpp"

namespace escape {

struct NormalFormOptions {
  // Position coordinate (0: q1, 1: q2) along which the saddle's neck runs; transit to the
  // right means escaping towards increasing values of this coordinate.
  int neck_coordinate = 0;
  // An eigenvalue counts as real (imaginary) when |Im| (|Re|) <= tolerance * max |eig|. The
  // sign of a real eigenvalue of A is judged against its own round-off instead (strong
  // damping makes beta1 tiny beside max |eig|; see docs/theory.md).
  double spectrum_tolerance = 1e-8;
  // Coupled when max |Delta_ij| over saddle-center pairs > tolerance * max |Delta|.
  double coupling_tolerance = 1e-10;

  bool IsValid(std::string* error) const;
};

// Type of the equilibrium of the full (damped) linearization A = M + D.
enum class DampedSaddleType {
  kSaddleCenter,  // no damping: +-lambda, +-i omega_p
  kSaddleFocus,   // beta1 > 0, -beta2 < 0, -delta +- i omega_d
  kOverdamped,    // beta1 > 0 and three negative real eigenvalues (saddle x node)
  kNotSaddle,     // not one unstable real eigenvalue with the rest stable
};

std::string to_string(DampedSaddleType type);

struct TwoDofDampedSpectrum {
  DampedSaddleType type = DampedSaddleType::kNotSaddle;
  // Ordered: beta1, -beta2, then the remaining pair (-delta +- i omega_d for a focus, the
  // two slower real eigenvalues for a node).
  std::array<std::complex<double>, 4> eigenvalues{};
  double beta1 = 0.0;    // unstable rate
  double beta2 = 0.0;    // fastest stable real rate (positive number)
  double delta = 0.0;    // decay rate of the focus (0 without damping)
  double omega_d = 0.0;  // damped frequency of the focus (0 for a node)
  // Real eigenbasis of A in the original coordinates: u1 (beta1, positive along the neck
  // coordinate), u2 (-beta2, negative along it, as u- of the conservative case), and u3,
  // u4 (real and imaginary parts of the focus eigenvector, or the two node directions).
  Matrix4 basis = Matrix4::Zero();
  // Left eigenvector n of A for beta1, scaled so that n . u1 = 1: the coefficient of the
  // unstable direction of a displacement dz is n . dz, and {n . dz = 0} is the stable
  // subspace (the paper's null-space method).
  State unstable_left = State::Zero();
  // Left eigenvector m of A for -beta2, scaled so that m . u2 = 1: the coefficient of the
  // fastest stable direction.
  State stable_left = State::Zero();
  std::string description;
};

struct SaddleNormalForm {
  double lambda = 0.0;
  double omega_p = 0.0;
  Matrix4 C = Matrix4::Identity();
  Matrix4 C_inverse = Matrix4::Identity();
  Matrix4 Lambda = Matrix4::Zero();
  Matrix4 Delta = Matrix4::Zero();
  std::array<std::complex<double>, 4> eigenvalues_M{};  // lambda, -lambda, i w_p, -i w_p
  bool coupled = false;
  double coupling_size = 0.0;      // max |Delta_ij| over saddle-center index pairs
  double symplectic_error = 0.0;   // max |C^T J C - J|
  double normal_form_error = 0.0;  // max |C^-1 M C - Lambda_standard|
  TwoDofDampedSpectrum damped;

  // Normal-form coordinates of a displacement from the equilibrium, and back.
  State to_normal(const State& dz) const { return C_inverse * dz; }
  State from_normal(const State& z) const { return C * z; }
};

// Throws SpectrumError (naming the eigenvalues found) unless M is an index-1 saddle:
// complex saddles (quartets), centers, saddle x saddle and degenerate or zero eigenvalues
// are all rejected. An over-damped or non-saddle A is reported in `damped`, not thrown.
SaddleNormalForm compute_normal_form(const TwoDofLinearization& linearization,
                                     const NormalFormOptions& options = {});

// The standard form of Lambda for given lambda and omega_p.
Matrix4 standard_lambda(double lambda, double omega_p);

}  // namespace escape
