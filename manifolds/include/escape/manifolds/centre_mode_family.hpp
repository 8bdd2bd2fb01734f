#pragma once
// Families of periodic orbits born at one centre mode of an index-1 saddle in N degrees of
// freedom (Lyapunov's centre theorem: one family per non-resonant centre frequency), with
// their Floquet bifurcations and the branches that cross them at branch points
// (continuation/floquet_bifurcation.hpp). For the spatial CR3BP at a collinear point: the
// planar Lyapunov family (the in-plane mode, z = p_z = 0), the vertical one (the out-of-plane
// mode), and the halo families that branch off the planar one where its vertical pair of
// multipliers passes +1.
//
// The boundary-value problem is posed in the displacement x = z - z* from the saddle, so the
// orbit's size is its amplitude (tolerances below 1e-4 absolute, as in lyapunov_orbit.hpp),
// with s = h = H(z* + x) - H(z*), the energy above the saddle, as the family's parameter, and
// the phase condition q_k = 0 of the mode's normal-form coordinate (C^-1 row k). The first
// orbit is corrected from the linear one of mode k at h_start:
//   z = z* + r (-sin(2 pi tau) C_qk - cos(2 pi tau) C_pk),  T = 2 pi / omega_k,
//   r = sqrt(2 h / omega_k)
// (q_k = 0 and decreasing at tau = 0, as for the 2-DOF Lyapunov orbits).
//
// Multipliers: the problem carries the flow's variational equations (flow.hpp, DOP853), so
// every orbit's monodromy is integrated along the true flow from its best-conditioned mesh
// point (orbit_monodromy); an orbit whose multipliers miss the Hamiltonian structure by more
// than multiplier_tolerance (FloquetMultipliers::error) makes the family incomplete.
//
// Periodicity: each orbit's initial state is integrated over its period on the true flow
// (DOP853 at 1e-13); an orbit that misses itself by more than periodicity_tolerance times its
// size is not periodic, and the family is computed again on a mesh twice as fine, up to
// max_mesh_doublings times (large, strongly unstable orbits need it).
//
// For N = 2 the one centre mode (k = 1) gives the Lyapunov family of the saddle (Zhong & Ross,
// section 2: the periodic orbit S^1_h continued into the nonlinear system).
//
//   const Saddle saddle = analyze_saddle(*system, guess);
//   const int planar = centre_mode_in_plane(saddle, 2);      // cr3bp: z is coordinate 2
//   CentreModeFamily f = centre_mode_family(*system, saddle, planar, 1e-4, 0.01);
//   for (const FloquetSpecialPoint& p : f.special_points) ...

#include <Eigen/Core>
#include <string>
#include <vector>

#include "escape/continuation/floquet_bifurcation.hpp"
#include "escape/continuation/periodic_orbit_family.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/saddle.hpp"

namespace escape {

// The centre mode k (1 .. N-1, the normal form's q_k = column k of C) whose columns have the
// smallest (centre_mode_in_plane) or the largest (centre_mode_out_of_plane) weight in the
// position coordinate `coordinate` and its momentum. Throws std::invalid_argument for a
// coordinate outside 0 .. N-1.
int centre_mode_in_plane(const Saddle& saddle, int coordinate);
int centre_mode_out_of_plane(const Saddle& saddle, int coordinate);

// diag(+-1) of size 2N with -1 at q_coordinate and p_coordinate: the reflection that keeps
// the plane q_c = p_c = 0 (for the CR3BP, coordinate 2: z -> -z).
Eigen::VectorXd coordinate_reflection(int degrees_of_freedom, int coordinate);

// The variational equations' integration for the monodromies: DOP853 at 1e-13 relative,
// 1e-15 absolute.
FlowOptions centre_mode_monodromy_flow();

// The problem of mode k's family in the displacement from the saddle (see above), with its
// transition from `monodromy_flow` (DOP853 only: the N-DOF flow). It keeps references to system
// and saddle: they must outlive it. Throws std::invalid_argument for a mode outside 1 .. N-1, a
// system that is not conservative or invalid flow options.
PeriodicOrbitProblem centre_mode_problem(
    const DynamicalSystem& system, const Saddle& saddle, int mode,
    const FlowOptions& monodromy_flow = centre_mode_monodromy_flow());

struct CentreModeFamilyOptions {
  PeriodicFamilyOptions continuation = default_continuation();
  FloquetBifurcationOptions bifurcations;
  FlowOptions monodromy_flow = centre_mode_monodromy_flow();
  // The largest FloquetMultipliers::error of a complete family's orbits.
  double multiplier_tolerance = 1e-6;
  // The check of each orbit on the true flow (see above): the largest periodicity residual
  // max |z(T) - z(0)| relative to the orbit's size max(max |z0|, max |z0 - z*|), and how many
  // times the mesh may be doubled when an orbit exceeds it.
  FlowOptions periodicity_flow = centre_mode_monodromy_flow();
  double periodicity_tolerance = 1e-6;
  int max_mesh_doublings = 2;

  static PeriodicFamilyOptions default_continuation() {
    return PeriodicFamilyOptions::from_a_saddle_centre();
  }
};

// One orbit's initial state integrated over its period on the true flow.
struct PeriodicityCheck {
  double residual = 0.0;  // max |z(T) - z(0)| (infinite when the integration failed)
  double size = 0.0;      // max(max |z0|, max |z0 - z*|), the scale of the tolerance
  bool periodic = false;  // residual <= periodicity_tolerance * size
};

struct CentreModeFamily {
  // The continuation's orbits (in displacement coordinates; the states are z* + x) and its
  // summary, and the special points along it.
  PeriodicFamily family;
  std::vector<FloquetSpecialPoint> special_points;
  // Of family.orbits and family.reported, in their order.
  std::vector<FloquetMultipliers> multipliers;
  std::vector<FloquetMultipliers> reported_multipliers;
  std::vector<PeriodicityCheck> periodicity;
  std::vector<PeriodicityCheck> reported_periodicity;
  double max_multiplier_error = 0.0;  // over all of them
  // The collocation mesh intervals the family was computed on (the options' or doubled).
  int mesh_intervals = 0;
  // True when the family reached h_end and every orbit's multiplier error is within
  // multiplier_tolerance and every orbit is periodic on the flow.
  bool complete = false;
  std::string message;
};

// Mode k's family from h_start to h_end (different, both of the mode's Krein sign). A first
// orbit that does not converge gives an empty family, complete = false and the reason in
// `message`. Throws std::invalid_argument as centre_mode_problem, for h_start = h_end,
// energies of the wrong sign or invalid options.
CentreModeFamily centre_mode_family(const DynamicalSystem& system, const Saddle& saddle, int mode,
                                    double h_start, double h_end,
                                    const CentreModeFamilyOptions& options = {});

// The branch crossing mode k's family at `branch_point` (a located branch point of it),
// switched onto along the direction that breaks `reflection` (amplitude > 0 and < 0 give the
// two mirror images) and continued to h_end. Throws as switch_branch.
CentreModeFamily switched_centre_mode_family(const DynamicalSystem& system, const Saddle& saddle,
                                             int mode, const FloquetSpecialPoint& branch_point,
                                             const Eigen::VectorXd& reflection, double amplitude,
                                             double h_end,
                                             const CentreModeFamilyOptions& options = {});

}  // namespace escape
