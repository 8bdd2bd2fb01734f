#pragma once
// The parameterization method for the 3-dimensional stable manifold W^s of a damped
// index-1 saddle z* (Cabre, Fontich and de la Llave; Haro, Canadell, Figueras, Luque and
// Mondelo, "The Parameterization Method for Invariant Manifolds", 2016): a polynomial
// K: R^3 -> R^4 of degree N and conjugate dynamics R: R^3 -> R^3 with
//   f(K(s)) = DK(s) R(s),   K(0) = z*,   DK(0) = B (the stable eigenvectors),
// R(s) = Lambda s + the resonant terms, solved order by order. K(s) lies on W^s, and the
// orbit of K(s) is K(phi_R^t(s)): no flight is needed to reach a point of W^s that K
// covers.
//
// Coordinates. s = (s1, s2, s3), real: s1 along the fast stable eigenvector (-beta2), (s2,
// s3) along the real and imaginary parts of the focus eigenvector v (-delta + i omega_d), so
// that Lambda = [-beta2] (+) [[-delta, omega_d], [-omega_d, -delta]] (or the two slower real
// eigenvalues of a node, Lambda diagonal). The columns of B are scaled so that the linear
// transition ellipsoid L(h) = E^s ∩ {H2 = h} lies in |s_j| <= 1: radii are in units of L(h).
//
// Order by order. With K known below degree n, the degree-n part of f(K) is A K_n plus what
// the lower degrees give, N_n; the vector field is a tape of elementary operations recorded
// from the model's templates (escape/core/vector_field_tape.hpp), evaluated in truncated
// Taylor arithmetic in s degree by degree (each elementary function by its recurrence from the
// Euler operator s . d/ds), once with K_n = 0 for N_n and once more, linearly, with K_n. The
// homological equation A K_n - DK_n Lambda s - B R_n = sum_{k<n} DK_(n+1-k) R_k - N_n is
// diagonal in the complex eigen-coordinates of A and the monomials of sigma = (s1, s2 - i s3,
// s2 + i s3): a coefficient alpha in the direction j is divided by lambda_j - alpha . lambda,
// except where that divisor is (nearly) zero, a resonance (e.g. -beta2 = -2 delta: the term
// s2^2 + s3^2 in the fast direction), whose term goes into R instead.
//
// Error. Beyond degree N, f(K) - DK R is the invariance defect e(s) = O(|s|^(N+1)). Its
// component along the unstable direction moves K(s) off W^s; the forward orbit contracts
// it, and the distance to W^s is at most max |n . e| / beta1 over the ball |s| <= |s(K)|
// (n the unstable left eigenvector). `error_bound(radius)` is that estimate, from samples on
// spheres; the trusted radius is where it reaches the requested tolerance.

#include <Eigen/Core>
#include <array>
#include <complex>
#include <string>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/types.hpp"

namespace escape {

struct ParameterizationOptions {
  int order = 20;  // N, the degree of K
  // A divisor lambda_j - alpha . lambda with |divisor| < resonance_tolerance |lambda_j| is
  // a (near-)resonance: its term is kept in R rather than divided by.
  double resonance_tolerance = 0.05;
  // The trusted radius: the largest sampled radius (units of L(h)) where error_bound
  // stays below this distance to W^s (state units).
  double trust_distance = 1e-12;
  double max_radius = 4.0;  // radii sampled up to this (units of L(h))
  // Whether the constructor samples error_bound on spheres for summary.trusted_radius
  // (users with their own domain, such as a cylinder, skip it).
  bool sample_spheres = true;

  bool IsValid(std::string* error) const;
};

// A resonant (or near-resonant) term of R: sigma^alpha in the equation of sigma_j.
struct ParameterizationResonance {
  int degree = 0;
  std::array<int, 3> exponents{};  // alpha, in sigma = (s1, s2 - i s3, s2 + i s3)
  int direction = 0;               // j: 0 fast, 1 and 2 the focus pair (or the node's)
  double divisor = 0.0;            // |lambda_j - alpha . lambda| / |lambda_j|
};

struct ParameterizationSummary {
  int order = 0;
  int tape_nodes = 0;                // elementary operations of the recorded vector field
  bool focus = false;                // saddle x focus (else over-damped: three real rates)
  std::array<double, 3> scales{};    // |s_j| <= 1 on L(h): the columns of B are scaled so
  std::vector<double> degree_norms;  // sum of |coefficients| of K_n, n = 0..N (n = 0: 0)
  std::vector<ParameterizationResonance> resonances;
  double linear_defect = 0.0;  // |f_1 - B Lambda| / |A B|: the tape's degree 1 checked
  // The error estimate sampled on spheres: radius (units of L(h)) and error_bound there.
  std::vector<double> radii, errors;
  double trusted_radius = 0.0;  // where the estimate reaches options.trust_distance
  double seconds = 0.0;         // to build K and sample the error
};

class StableManifoldParameterization {
 public:
  // The system is the fixed-size system of a 2-DOF model (make_system builds it for one),
  // here and in the methods that take one. Throws std::invalid_argument for another system or
  // N, invalid options, a saddle without damping, a system whose vector field cannot be
  // recorded as a tape, or H2 not positive on E^s.
  StableManifoldParameterization(const DynamicalSystem& system, const Saddle& saddle, double energy,
                                 const ParameterizationOptions& options = {});

  int order() const { return order_; }
  const ParameterizationSummary& summary() const { return summary_; }
  const State& equilibrium() const { return equilibrium_; }
  const Eigen::Matrix<double, kStateDimension, 3>& linear_part() const { return linear_; }  // B
  const Eigen::Matrix3d& linear_dynamics() const { return lambda_; }  // Lambda

  // K(s) and DK(s).
  State point(const Eigen::Vector3d& s) const;
  State point(const Eigen::Vector3d& s, Eigen::Matrix<double, kStateDimension, 3>* jacobian) const;
  // K and DK truncated at `degree` (clamped to 1..order): cheaper, for Newton's first steps.
  State point(const Eigen::Vector3d& s, Eigen::Matrix<double, kStateDimension, 3>* jacobian,
              int degree) const;
  // Component i of K truncated at `degree`.
  double component(const Eigen::Vector3d& s, int i, int degree) const;
  // R(s), the conjugate dynamics.
  Eigen::Vector3d dynamics(const Eigen::Vector3d& s) const;
  // The invariance defect f(K(s)) - DK(s) R(s).
  State defect(const DynamicalSystem& system, const Eigen::Vector3d& s) const;
  // phi_R^t(s), the flow of R (exact where R = Lambda s, else RK4).
  Eigen::Vector3d flow(const Eigen::Vector3d& s, double t) const;
  // exp(Lambda t).
  Eigen::Matrix3d linear_flow(double t) const;
  // Whether R has resonant terms (else R(s) = Lambda s).
  bool resonant() const { return !r_linear_; }
  // The estimate of the distance from K(s) to W^s for |s| <= radius (see the header).
  double error_bound(const DynamicalSystem& system, double radius) const;
  // The same estimate over the cylinder |s1| <= fast_radius, |(s2, s3)| <= focus_radius,
  // which the linear part of R maps into itself (forward orbits of its points stay in it).
  double cylinder_error_bound(const DynamicalSystem& system, double fast_radius,
                              double focus_radius) const;
  // The coefficients of K_n (state displacement per monomial s1^a s2^b s3^c, a + b + c = n,
  // in the order of monomial_exponents(n)).
  std::vector<State> coefficients(int degree) const;
  static std::vector<std::array<int, 3>> monomial_exponents(int degree);
  // s of a displacement dz in the stable subspace (least squares: K's linear part inverted).
  Eigen::Vector3d linear_coordinates(const State& dz) const;

 private:
  State defect_on(const TwoDofSystem& system, const Eigen::Vector3d& s) const;
  void build(const TwoDofSystem& system, const ParameterizationOptions& options);
  void sample_error(const TwoDofSystem& system, const ParameterizationOptions& options);
  void build_tables();
  void fill_monomials(const Eigen::Vector3d& s, int degree, Eigen::VectorXd& mono) const;

  // K and DK evaluated as one product with the monomials: rows 0..3 K, 4 + 4 j + i the
  // derivative of K_i in s_j; R likewise.
  static constexpr int kTableRows = kStateDimension * 4;

  int order_ = 0;
  State equilibrium_ = State::Zero();
  State unstable_ = State::Zero();       // u1
  State unstable_left_ = State::Zero();  // n, n . u1 = 1
  double beta1_ = 0.0;
  Matrix4 a_ = Matrix4::Zero();
  Eigen::Matrix<double, kStateDimension, 3> linear_ =
      Eigen::Matrix<double, kStateDimension, 3>::Zero();
  Eigen::Matrix<double, 3, kStateDimension> from_linear_ =
      Eigen::Matrix<double, 3, kStateDimension>::Zero();
  Eigen::Matrix3d lambda_ = Eigen::Matrix3d::Zero();
  std::array<std::complex<double>, 4> eigenvalues_{};  // beta1, then those of sigma
  bool focus_ = false;
  // Coefficients in graded order (monomial_exponents), K's components and R's.
  std::array<std::vector<double>, kStateDimension> k_;
  std::array<std::vector<double>, 3> r_;
  bool r_linear_ = true;  // no resonant terms
  Eigen::Matrix<double, kTableRows, Eigen::Dynamic> table_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> r_table_;
  ParameterizationSummary summary_;
};

}  // namespace escape
