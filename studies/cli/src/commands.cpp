#include <algorithm>
#include <string>

#include "escape/cli/command.hpp"

namespace escape::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"boundary",
       "the boundary of transit orbits on a section at energy h: nonlinear (bisection, stable "
       "manifold, nonlinear ellipsoid) or linear",
       "The boundary of the transit orbits on a section at energy h (Zhong & Ross, section\n"
       "4.3), in the section's free coordinates. The model, energy and section options are\n"
       "those of `escape transition` (see `escape transition --help`).\n"
       "\n"
       "--method linear   the linear trace, exactly the trace of `escape transition`, with\n"
       "                  --rays points. An empty trace is a result (exit status 0).\n"
       "--method bisection  the nonlinear boundary: --rays rays leave the centre of the\n"
       "                  linear trace, spread evenly in angle in the trace's own coordinates\n"
       "                  (where the trace is the unit circle). Along each ray a transit /\n"
       "                  non-transit bracket is found (starting on the trace and growing by\n"
       "                  1.5) and bisected until it is --tol wide, relative to the trace's\n"
       "                  size (--tol 1e-10: 1e-10 of the centre's distance to the trace\n"
       "                  along the ray). A point transits if its orbit, integrated forward,\n"
       "                  leaves the neck |xi| < w through the far side. xi is the saddle's\n"
       "                  neck coordinate (q1 - p1 of the normal form, scaled to the neck\n"
       "                  position); the half width w is --neck-width, by default 5 times\n"
       "                  the largest |xi| on the linear trace, and must exceed that (a\n"
       "                  section across xi = 0 gives a warning). An orbit that stays in the\n"
       "                  neck past --time-limit (default 60 / lambda) is undecided: its ray\n"
       "                  fails and is reported, never guessed. Points of the section where\n"
       "                  the energy cannot be reached count as outside. The momentum is\n"
       "                  closed with the full H (--energy-mode full) or with H2\n"
       "                  (--energy-mode quadratic, the paper's choice for the PCR3BP with\n"
       "                  drag). Bisection needs a transit start point: an empty linear\n"
       "                  trace is an error (exit status 1). Rays run on --threads threads.\n"
       "--method manifold  the nonlinear boundary as the saddle's stable manifold cut by\n"
       "                  {energy = h} and the section (damped saddles only): shots from the\n"
       "                  linear stable subspace near the saddle, integrated backward to the\n"
       "                  section with the variational equations, traced around by\n"
       "                  pseudo-arclength continuation, then solved by Newton on the same\n"
       "                  --rays (or --points) rays as bisection, to --tol (energy relative\n"
       "                  to h, ray angle in radians). --time-limit bounds each backward\n"
       "                  flight. Its summary adds newton_iterations, closed, forward_time,\n"
       "                  start {azimuth, scale, linear_azimuth, shots, azimuths_tried},\n"
       "                  trace {steps, rejected, stop} and refinement {refined,\n"
       "                  forward_flights, max_correction} (the rays' start points moved onto\n"
       "                  W^s by forward flights where the backward flights are short);\n"
       "                  neck is absent; threads are the rays' threads.\n"
       "--method ellipsoid  the nonlinear transition ellipsoid W^s ∩ {energy = h} (damped\n"
       "                  saddles only) cut by the section on --rays meridians of the sphere\n"
       "                  that charts it; the points are ordered by their angle about the\n"
       "                  linear trace's centre. Its summary adds closed,\n"
       "                  max_section_residual, max_energy_residual and\n"
       "                  toward_saddle_fraction; --tol and --neck-width do not apply.\n"
       "\n"
       "Output. JSON is the default (--json says so explicitly), with the keys\n"
       "  method               \"bisection\", \"manifold\", \"ellipsoid\" or \"linear\"\n"
       "  model, parameters, equilibrium, energy, energy_mode, kind, section\n"
       "                       as in `escape transition`\n"
       "  neck                 {half_width, time_limit} (bisection only)\n"
       "  points               the boundary points [[u, v], ...], in ray order\n"
       "  summary              {rays, rays_ok, rays_failed, integrations (orbits integrated),\n"
       "                        undecided (orbits), wall_time (seconds), threads, tolerance\n"
       "                        (null for linear and ellipsoid), stop (complete, partial,\n"
       "                        empty, no start, trace incomplete)}\n"
       "  failed_rays          [{angle (radians, in the trace's own coordinates), reason}]\n"
       "  linear_trace         {empty, reason (only when empty), center, semi_axes, angle,\n"
       "                        area}: the linear trace's ellipse, as in `escape transition`\n"
       "  comparison           (the nonlinear methods) the boundary against the linear\n"
       "                       trace at the same ray directions, in the trace's own\n"
       "                       coordinates: {relative_hausdorff (Hausdorff distance in units\n"
       "                       of the trace's size), relative_area_linear,\n"
       "                       relative_area_boundary, relative_area_overlap (areas of the two\n"
       "                       polygons and of their overlap over the trace ellipse's area)}.\n"
       "A failed ray is left out of points (with a warning on stderr); fewer than 3 boundary\n"
       "points is an error. --csv prints only the points, one row per point, under a header\n"
       "naming the free coordinates (e.g. dy,dpy). Numbers are printed with round-trip\n"
       "precision in both formats.\n"
       "\n"
       "Examples:\n"
       "  escape boundary --method bisection --model ball --set omega=1 --set c_d=0.5 \\\n"
       "      --energy 0.01 --section dx=-0.02 --rays 64\n"
       "  escape boundary --method manifold --model ball --set omega=1 --set c_d=0.5 \\\n"
       "      --energy 0.01 --section dx=-0.02 --points 256 --tol 1e-10\n"
       "  escape boundary --method linear --model ball --set omega=1 --set c_d=0.5 \\\n"
       "      --energy 0.01 --section dx=-0.02 --csv > linear.csv\n",
       run_boundary},
      {"continue", "follow a named equilibrium in a real parameter (pseudo-arclength continuation)",
       "Solves for the named equilibrium at the parameter's current value (defaults and\n"
       "--set), then continues it to --to, through folds, stopping when the target is\n"
       "reached, the branch closes or a step limit is hit. CSV by default (one row per\n"
       "point), JSON with --json: `points` and `special_points` (type fold, hopf,\n"
       "branch/saddle-node, stability change; the parameter under its own name; state) and\n"
       "`summary` with `stop_reason`. The summary line also goes to stderr.\n"
       "Exit status 1 if the branch stops short of --to (stop_reason \"max steps\", \"step\n"
       "size below minimum\" or \"corrector failed\"): the points computed are still printed\n"
       "and stderr says where and why it stopped. Reaching --to, --min or --max or a closed\n"
       "loop is complete (exit status 0).\n"
       "\n"
       "Example:\n"
       "  escape continue --model pcr3bp --set mu=9.537e-4 --set drag=external --from L1 \\\n"
       "      --param c_h --to 0.2 --json\n",
       run_continue},
      {"linearize",
       "solve for an equilibrium, linearize there and compute the symplectic normal form (JSON)",
       "Prints one JSON object: the model, all parameter values, the equilibrium and the\n"
       "solver summary, the matrices M = J Hess H, D = dQ/dz, A = M + D, the normal form\n"
       "(lambda, omega_p, C, Lambda = C^-1 M C, Delta = C^-1 D C, coupling) and the damped\n"
       "spectrum of A (type, rates, real eigenbasis, and the left eigenvectors unstable_left\n"
       "and stable_left of its unstable and fastest stable eigenvalues). Matrices are\n"
       "row-major nested arrays, complex numbers [re, im].\n"
       "\n"
       "Example:\n"
       "  escape linearize --model ball --set omega=1.5 --set c_d=0.1\n",
       run_linearize},
      {"lyapunov",
       "the family of Lyapunov periodic orbits of a conservative saddle over an energy range",
       "Lyapunov periodic orbits around the named saddle (--from, e.g. L1; default the model's\n"
       "first equilibrium) at energies h = H - H(saddle) in --energy-range a:b. The family is\n"
       "followed from h = a to h = b by orthogonal collocation of the whole orbit (in the\n"
       "saddle's normal-form coordinates, adaptive mesh) and pseudo-arclength continuation;\n"
       "each orbit starts on the section q2 = 0, its multipliers come from the collocation,\n"
       "its periodicity residual from integrating the initial state over the period. The\n"
       "first orbit starts from the linear periodic orbit, so take a small. The model must be\n"
       "conservative (no damping / drag).\n"
       "\n"
       "--orbits N (N >= 2) reports N orbits at energies evenly spaced in [a, b], each\n"
       "corrected at its own energy; without it every point of the continuation is reported,\n"
       "each corrected at its own energy too. An orbit is converged when the periodicity\n"
       "residual is below its tolerance and its h is within energy_tolerance (1e-9,\n"
       "relative) of the energy asked for; otherwise its stop says why. --max-steps (default\n"
       "400) limits the steps of the continuation; --mesh-intervals (default 40, degree 6)\n"
       "sets the first collocation mesh (doubled, up to twice, while an orbit misses itself on\n"
       "the flow by more than 1e-6 of its state: stop \"not periodic on the flow\").\n"
       "\n"
       "Output. CSV by default: index, energy (the value of H on the orbit), h (H - H(saddle)),\n"
       "period, stability_index ((lambda_u + 1/lambda_u) / 2), the four Floquet multipliers\n"
       "(re, im; lambda_u, the trivial pair near 1, 1/lambda_u), the initial state (the model's\n"
       "coordinates), periodicity_residual (max |z(T) - z(0)|), iterations, residual, stop.\n"
       "--json: model, parameters, equilibrium, lambda, omega_p, linear_period (2 pi /\n"
       "omega_p), energy_range, `orbits` [{energy, h, period, multipliers [[re, im],\n"
       "...], stability_index, state, periodicity_residual, summary {stop, iterations,\n"
       "residual, tolerance, energy_error (|h - asked| / asked), energy_tolerance}}] and\n"
       "`summary` {complete, message, orbits, continuation\n"
       "{stop_reason, steps, rejected_steps, newton_iterations, max_residual}, wall_time}.\n"
       "Exit status 1 if the family is incomplete (the orbits found are still printed).\n"
       "\n"
       "Example:\n"
       "  escape lyapunov --model pcr3bp --set mu=9.537e-4 --from L1 --energy-range 1e-4:1e-3 \\\n"
       "      --orbits 5 --json\n",
       run_lyapunov},
      {"models", "list the built-in models, their parameters, coordinates and equilibria",
       "Example:\n"
       "  escape models\n"
       "  escape models --json --model ball\n",
       run_models},
      {"transition",
       "the linear transition tube or ellipsoid at energy h, on a section and in positions",
       "The linear boundary of transit orbits at energy h (Zhong & Ross, sections 2-4) is\n"
       "{l . dz = 0, H2(dz) = h}, dz the displacement from the saddle: the transition tube\n"
       "without damping (l = q1, the normal-form coordinate), the transition ellipsoid with\n"
       "damping (l = n, the left eigenvector of A for its unstable eigenvalue). Orbits inside\n"
       "it transit the neck; orbits outside do not.\n"
       "\n"
       "Energy. --energy h is the initial energy above the saddle, h > 0. With\n"
       "--energy-mode full (the default) h = H(z) - H(z_saddle) for the model's full\n"
       "Hamiltonian; with --energy-mode quadratic h = H2(dz) = dz^T Hess H(z_saddle) dz / 2.\n"
       "The linear geometry is the same in both modes (it always uses H2 = h); the mode is\n"
       "recorded in the output.\n"
       "\n"
       "Section. --section COORD=VALUE fixes a position coordinate at an absolute value in\n"
       "the model's canonical coordinates (see `escape models`); dCOORD=VALUE fixes it at a\n"
       "displacement from the equilibrium. The trace is given in the two free coordinates,\n"
       "the other position and its momentum as displacements (a section in x: dy, dpy); the\n"
       "momentum conjugate to COORD is closed by the energy. Momentum sections are rejected.\n"
       "\n"
       "Output. JSON is the default (--json says so explicitly), with the keys\n"
       "  model, parameters, equilibrium {name, coordinates, state}, energy, energy_mode,\n"
       "  kind                 \"tube\" (no damping) or \"ellipsoid\" (damping)\n"
       "  section              {spec, coordinate, value, displacement, free_coordinates}\n"
       "  trace                {empty, reason (only when empty), points [[u, v], ...],\n"
       "                        center [u, v], semi_axes [major, minor], angle (radians, of\n"
       "                        the major axis from the u axis, in (-pi/2, pi/2]), area,\n"
       "                        toward_saddle_fraction (of the points whose velocity crosses\n"
       "                        the section towards the saddle)}\n"
       "  configuration        the projection onto positions (displacements, coordinates\n"
       "                        [dq1, dq2]): shape \"ellipse\" (the ellipse of transition:\n"
       "                        center, semi_axes, angle, area) or \"strip\" (direction,\n"
       "                        normal, half_width: |normal . dq| <= half_width); without\n"
       "                        damping also unstable_strip (the unstable tube's strip) and\n"
       "                        periodic_orbit (positions of the periodic orbit of energy h)\n"
       "  lambda, omega_p, coupled   from the normal form (as in `escape linearize`).\n"
       "An empty trace (the boundary does not reach the section at this energy, e.g. under\n"
       "strong damping) is a result, not an error: trace.empty is true, trace.reason says\n"
       "why, the ellipse fields are null and the exit status is 0.\n"
       "\n"
       "--csv prints only the trace points, one row per point, under a header naming the free\n"
       "coordinates (e.g. dy,dpy); an empty trace prints the header alone, with a note on\n"
       "stderr. Numbers are printed with round-trip precision in both formats.\n"
       "\n"
       "Examples:\n"
       "  escape transition --model ball --set omega=1 --set c_d=0.5 --energy 0.01 \\\n"
       "      --section dx=-0.02\n"
       "  escape transition --model ball --set omega=1 --energy 0.01 --section dx=-0.02 \\\n"
       "      --csv --points 200 > trace.csv\n",
       run_transition},
  };
  return list;
}

const Command& find_command(std::string_view name) {
  const auto& list = commands();
  const auto it =
      std::find_if(list.begin(), list.end(), [&](const Command& c) { return c.name == name; });
  if (it == list.end()) {
    std::string valid;
    for (const Command& command : list) {
      valid += (valid.empty() ? "" : ", ") + std::string(command.name);
    }
    throw UsageError("unknown command '" + std::string(name) + "'; valid commands: " + valid);
  }
  return *it;
}

}  // namespace escape::cli
