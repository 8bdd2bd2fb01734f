#pragma once
// Internal to the 2-DOF stable-manifold boundary and nonlinear transition ellipsoid
// (stable_manifold_boundary.cpp, nonlinear_transition_ellipsoid.cpp).
//
// The stable subspace E^s of a damped index-1 saddle (3-dimensional in 2 DOF), charted by
// the unit sphere: y in S^2 maps to the point q(y) of the linear transition ellipsoid
// L(h) = E^s ∩ {H2 = h}, and to its image exp(A tau) q(y) under the linear flow for a time
// tau, the start surface from which the nonlinear methods fly backward onto W^s. Both the
// stable-manifold boundary and the nonlinear transition ellipsoid start there.
//
// With B an orthonormal basis of E^s and Q = B^T Hess H B / 2 (H2 on E^s, positive definite
// at a saddle), q(y) = B S y with the scaling S = sqrt(h) Q^(-1/2). A frame of the sphere
// whose pole is normal to {z_i = const} makes the linear trace on a section {z_i = c} a
// latitude. Near the saddle, W^s is a graph over E^s along the unstable eigenvector u1:
// dz = B c + (c^T G c / 2) u1 + O(|c|^3), G the quadratic graph.

#include <Eigen/Core>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/types.hpp"

namespace escape {

// A frame of the chart's sphere: pole and two orthonormal directions completing it.
struct SphereFrame {
  Eigen::Vector3d pole, e1, e2;
  double pole_extent = 0.0;  // max of z_i - z*_i on L(h): at the pole
};

class StableSubspaceChart {
 public:
  using Basis = Eigen::Matrix<double, kStateDimension, kStateDimension - 1>;
  using Frame = SphereFrame;

  // Throws std::invalid_argument for a saddle without damping (no 3-dimensional stable
  // subspace: the conservative stable set is the tube), h or tau not > 0, or H2 not
  // positive on E^s.
  StableSubspaceChart(const TwoDofSaddle& saddle, double energy, double forward_time);

  double energy() const { return energy_; }
  double forward_time() const { return tau_; }
  const Basis& basis() const { return basis_; }                    // B
  const Eigen::Matrix3d& scaling() const { return scaling_; }      // S: y -> c = B^T q
  const Eigen::Matrix3d& unscaling() const { return unscaling_; }  // S^-1
  const Basis& to_linear() const { return to_linear_; }            // y -> q(y) = B S y on L(h)
  const Basis& to_start() const { return to_start_; }              // y -> exp(A tau) B S y
  const State& unstable() const { return unstable_; }              // u1
  const State& unstable_left() const { return unstable_left_; }    // n, with n . u1 = 1

  // The sphere coordinates y of a displacement dz: its E^s part (the component along u1
  // dropped) mapped back through to_linear, in the least-squares sense.
  Eigen::Vector3d sphere_coordinates(const State& dz) const;

  // The frame whose pole is normal to {z_i = const} (i a position or momentum index 0..3).
  Frame frame(int coordinate) const;

  // G of the quadratic graph of W^s over E^s. Invariance at second order is the Sylvester
  // equation A_s^T G + G A_s - beta1 G = F, A_s = B^T A B, F_ij = n . F2(b_i, b_j), with F2
  // the second derivative of the vector field (central differences of its exact Jacobian).
  Eigen::Matrix3d quadratic_graph(const TwoDofSystem& system) const;

 private:
  State equilibrium_;
  Matrix4 a_;  // A = M + D at the saddle
  double beta1_;
  double energy_;
  double tau_;
  Basis basis_;
  Eigen::Matrix3d scaling_;
  Eigen::Matrix3d unscaling_;
  Basis to_linear_;
  Basis to_start_;
  Eigen::Matrix<double, kStateDimension - 1, kStateDimension> from_linear_;
  State unstable_;
  State unstable_left_;
};

}  // namespace escape
