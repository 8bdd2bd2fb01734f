#pragma once
// The symplectic normal form of an index-1 saddle in N degrees of freedom: saddle x
// center^(N-1), for a Hamiltonian matrix M = J Hess H of any even size 2N (N >= 2), with the
// damping matrix D carried into the normal-form coordinates.
//
// In normal-form coordinates z = (q1, ..., qN, p1, ..., pN), zbar = C z with C^T J C = J,
//   H2 = lambda q1 p1 + sum_k sigma_k omega_k / 2 (q_k^2 + p_k^2),   k = 2 .. N,
// with omega_2 <= ... <= omega_N (ascending) and sigma_k = +-1 the Krein signature of the
// mode (+1 for a mechanical H with a positive-definite centre part; -1 can occur with
// gyroscopic terms, and no symplectic change of coordinates removes it). The damping becomes
// Delta = C^-1 D C; its 2x2 blocks between the saddle plane (q1, p1) and each centre plane
// (q_k, p_k) say which centre modes the damping couples to the saddle.
//
// Construction (docs/theory.md, "N degrees of freedom"):
//   - the saddle pair: unit eigenvectors u+- of +-lambda; u+ positive along the neck
//     coordinate, u+^T J u- > 0; columns u+- / sqrt(u+^T J u-);
//   - the centre frequencies are grouped into clusters of (nearly) equal values (within
//     cluster_tolerance x max |eig|); each cluster's invariant subspace (dimension m, the
//     number of frequencies in it) is found by block inverse iteration at the cluster's mean
//     frequency, robust to equal frequencies where single eigenvectors are not defined;
//   - in that subspace the Hermitian form K(w, w') = w^H J w' / (2i) is diagonalised, and the
//     basis scaled so that K = diag(sigma): the real and imaginary parts u_k, v_k of each
//     vector give the columns of q_k and p_k (v_k -> -v_k where sigma = -1), symplectic to
//     round-off whatever the multiplicity;
//   - phase of a mode alone in its cluster: its component along the position coordinate
//     (other than the neck's) of largest modulus is made real and positive (in 2 DOF: the
//     transverse coordinate, the convention of compute_normal_form).
// Within a cluster of nearly equal but distinct frequencies the normal form keeps their
// small coupling (a block of size ~ their spread): normal_form_error reports it.

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

namespace escape {

struct SymplecticNormalFormOptions {
  // Position coordinate (0 .. N-1) along which the neck runs: q1 > 0 escapes towards
  // increasing values of it.
  int neck_coordinate = 0;
  // An eigenvalue counts as real (imaginary) when |Im| (|Re|) <= tolerance * max |eig|.
  double spectrum_tolerance = 1e-8;
  // Centre frequencies closer than this (relative to max |eig|) share one eigenspace.
  double cluster_tolerance = 1e-6;
  // A centre plane is coupled to the saddle plane when its block of Delta exceeds
  // tolerance * max |Delta|.
  double coupling_tolerance = 1e-10;

  bool IsValid(std::string* error) const;
};

// The spectrum of the damped linearization A = M + D, classified in N DOF: an index-1 saddle
// keeps one unstable real eigenvalue beta1 with every other eigenvalue stable; the stable
// ones are real (node directions) or complex pairs (foci). The sign of a real eigenvalue is
// judged against its own round-off (its condition number), as in 2 DOF: strong damping makes
// beta1 tiny beside max |eig| and still well resolved.
struct DampedSpectrum {
  bool saddle = false;  // one unstable real eigenvalue, all others stable
  bool damped = false;  // D != 0
  double beta1 = 0.0;
  // The stable eigenvalues: the real ones (fastest first), then one of each complex pair
  // (Im > 0, slowest decay first).
  std::vector<double> stable_real;
  std::vector<std::complex<double>> foci;
  // Left eigenvector n of A for beta1 with n . u1 = 1 (u1 the unit unstable eigenvector,
  // positive along the neck coordinate): {n . dz = 0} is the stable subspace.
  Eigen::VectorXd unstable_left;
  Eigen::VectorXd unstable;  // u1
  // The fastest stable real eigenvalue -beta2 (the damped -lambda), its unit eigenvector u2
  // (negative along the neck coordinate, as u- of the conservative case) and left
  // eigenvector m with m . u2 = 1: k2 = m . dz is the coefficient of u2.
  double beta2 = 0.0;
  Eigen::VectorXd stable;
  Eigen::VectorXd stable_left;
  // "saddle x center^2" (undamped), "saddle x focus^2", "saddle x node x focus" (a node:
  // two real stable directions in place of a focus), or "not a saddle ..." with the
  // eigenvalues.
  std::string description;
};

struct SymplecticNormalForm {
  int degrees_of_freedom = 0;
  double lambda = 0.0;
  std::vector<double> omegas;    // omega_2 .. omega_N, ascending
  std::vector<int> krein_signs;  // sigma_k, +1 or -1, one per omega
  std::vector<int> clusters;     // the cluster of (nearly) equal frequencies of each omega
  Eigen::MatrixXd C;
  Eigen::MatrixXd C_inverse;
  Eigen::MatrixXd Lambda;          // C^-1 M C
  Eigen::MatrixXd Delta;           // C^-1 D C
  Eigen::VectorXcd eigenvalues_M;  // lambda, -lambda, then +-i omega_k in the order of omegas
  double symplectic_error = 0.0;   // max |C^T J C - J|
  double normal_form_error = 0.0;  // max |Lambda - standard_normal_form_matrix(...)|
  // coupling(k) = max |Delta_ij| over i in the saddle plane {0, N}, j in centre plane
  // {k, N + k} and back (k = 1 .. N-1; entry 0 unused, 0).
  Eigen::VectorXd coupling;
  std::vector<int> coupled_centers;  // the k (1 .. N-1) whose plane the damping couples
  bool coupled = false;
  double coupling_size = 0.0;           // max of coupling
  DampedSpectrum damped;                // of A = M + D
  SymplecticNormalFormOptions options;  // what it was computed with (the neck coordinate, ...)
};

// The canonical J = [[0, I_N], [-I_N, 0]] of size 2N.
Eigen::MatrixXd symplectic_matrix(int degrees_of_freedom);

// H2's matrix in normal-form coordinates: Lambda for lambda, the omegas and their signs.
// Throws std::invalid_argument when the sizes disagree.
Eigen::MatrixXd standard_normal_form_matrix(double lambda, const std::vector<double>& omegas,
                                            const std::vector<int>& krein_signs);

// For N = 2 the result is the fixed-size construction of normal_form.hpp, bit for bit (where
// that construction takes the saddle; a centre of negative Krein signature goes the general
// way), so a 2-DOF model has the same numbers in both layers.
// Throws SpectrumError (errors.hpp, naming the eigenvalues) unless M is an index-1 saddle x
// center^(N-1), and std::invalid_argument for matrices that are not square of even size
// >= 4, of different sizes, not finite, or invalid options.
SymplecticNormalForm symplectic_normal_form(const Eigen::MatrixXd& M, const Eigen::MatrixXd& D,
                                            const SymplecticNormalFormOptions& options = {});

}  // namespace escape
