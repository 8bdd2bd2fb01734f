// Study: the families of periodic orbits of the spatial Earth-Moon CR3BP at L1: the planar
// Lyapunov family, the vertical Lyapunov family and the two halo families (north and south)
// that branch off the planar one at its first branch point BP1.
//
// Problem. Spatial CR3BP (cr3bp, preset earth-moon, no drag) at L1. The planar and vertical
// families are the centre-mode families of the in-plane and out-of-plane modes
// (centre_mode_family.hpp), followed in h = H - H(L1) from h_start; the planar family's
// special points (branch points where its vertical pair of multipliers passes +1, period
// doublings, folds) come from floquet_bifurcation.hpp. At BP1 the halo branch is switched onto
// with the amplitudes +a and -a along the direction that breaks z -> -z, each continued to
// h_halo_end: both branches are computed (not one reflected), and the reflection of one
// against the other checks the switch. North is the branch that reaches farther to z > 0.
//
// Output (directory = first argument, default out/spatial_families):
//   families.csv  family (0 planar, 1 vertical, 2 halo north, 3 halo south), h, energy,
//                 period, jacobi, max |z|, x range, the traces of the two non-trivial pairs
//                 of multipliers: every orbit of each continuation
//   orbits.csv    family, orbit, tau, x, y, z: the orbits drawn in 3-D (args["drawn"] per
//                 family, at evenly spaced h), sampled at args["samples"] points
//   special.csv   family, index, type (0 branch point, 1 period doubling, 2 fold), h,
//                 energy, period, jacobi, test value, located
//   meta.json     parameters, L1 and the primaries, each family's summary, the special
//                 points with labels (BP1, BP2, PD1, LP1, ...), the mirror check, timing
//
// Usage: study_spatial_families [OUTPUT_DIR] [NAME=VALUE ...]

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/centre_mode_family.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;
using Eigen::VectorXd;

const std::string kStudy = "spatial_families";
constexpr int kPlane = 2;  // z: the planar family lies in z = p_z = 0
const std::vector<std::string> kFamilyNames = {"planar", "vertical", "halo_north", "halo_south"};

double jacobi(double energy, double mu) {
  return -2.0 * energy - mu * (1.0 - mu);
}

double max_abs_z(const PeriodicOrbitSolution& o) {
  return o.values.row(kPlane).cwiseAbs().maxCoeff();
}

// Evenly spaced energies a .. b (count >= 2), b exactly.
std::vector<double> evenly(double a, double b, int count) {
  std::vector<double> at;
  for (int k = 0; k < count; ++k) at.push_back(k + 1 == count ? b : a + (b - a) * k / (count - 1));
  return at;
}

int type_index(FloquetPointType t) {
  switch (t) {
    case FloquetPointType::kBranchPoint:
      return 0;
    case FloquetPointType::kPeriodDoubling:
      return 1;
    case FloquetPointType::kFold:
      return 2;
  }
  return -1;
}

// BP1, BP2, ..., PD1, ..., LP1, ... in the family's order.
std::vector<std::string> labels(const std::vector<FloquetSpecialPoint>& points) {
  int bp = 0, pd = 0, lp = 0;
  std::vector<std::string> out;
  for (const FloquetSpecialPoint& p : points) {
    switch (p.type) {
      case FloquetPointType::kBranchPoint:
        out.push_back("BP" + format_number(++bp));
        break;
      case FloquetPointType::kPeriodDoubling:
        out.push_back("PD" + format_number(++pd));
        break;
      case FloquetPointType::kFold:
        out.push_back("LP" + format_number(++lp));
        break;
    }
  }
  return out;
}

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  const double h_start = args["h_start"], h_planar_end = args["h_planar_end"];
  const double h_vertical_end = args["h_vertical_end"], h_halo_end = args["h_halo_end"];
  const double amplitude = args["amplitude"];
  const int drawn = static_cast<int>(args["drawn"]), samples = static_cast<int>(args["samples"]);
  if (!(h_start > 0.0) || !(h_planar_end > h_start) || !(h_vertical_end > h_start) ||
      !(amplitude > 0.0) || !(args["max_step"] > 0.0) || drawn < 2 || samples < 16) {
    throw std::invalid_argument(
        "need 0 < h_start < h_planar_end, h_start < h_vertical_end, amplitude > 0, max_step > "
        "0, drawn >= 2, samples >= 16; got " +
        format_number(h_start) + ", " + format_number(h_planar_end) + ", " +
        format_number(h_vertical_end) + ", " + format_number(amplitude) + ", " +
        format_number(args["max_step"]) + ", " + format_number(drawn) + ", " +
        format_number(samples));
  }
  const double cpu0 = process_cpu_seconds();
  const ModelEntry& entry = find_model("cr3bp");
  const ParameterValues values = entry.resolve({{"preset", "earth-moon"}});
  const auto system = entry.make_system(values);
  const Saddle saddle = analyze_saddle(*system, find_equilibrium(entry, values, "L1").guess);
  const double h_star = system->hamiltonian(saddle.state());
  const double mu = values.real("mu");
  const int planar = centre_mode_in_plane(saddle, kPlane);
  const int vertical = centre_mode_out_of_plane(saddle, kPlane);
  const PeriodicOrbitProblem planar_problem = centre_mode_problem(*system, saddle, planar);
  const PeriodicOrbitProblem vertical_problem = centre_mode_problem(*system, saddle, vertical);

  // A short largest step: a smooth period-energy curve (the continuation's default is 0.1).
  CentreModeFamilyOptions base;
  base.continuation.max_step = args["max_step"];
  CentreModeFamilyOptions planar_options = base;
  planar_options.continuation.report_parameters = evenly(h_start, h_planar_end, drawn);
  const CentreModeFamily planar_family =
      centre_mode_family(*system, saddle, planar, h_start, h_planar_end, planar_options);
  if (!planar_family.complete) throw std::runtime_error("planar family: " + planar_family.message);
  CentreModeFamilyOptions vertical_options = base;
  vertical_options.continuation.report_parameters = evenly(h_start, h_vertical_end, drawn);
  const CentreModeFamily vertical_family =
      centre_mode_family(*system, saddle, vertical, h_start, h_vertical_end, vertical_options);
  if (!vertical_family.complete) {
    throw std::runtime_error("vertical family: " + vertical_family.message);
  }

  const std::vector<std::string> planar_labels = labels(planar_family.special_points);
  const auto bp1_it = std::find(planar_labels.begin(), planar_labels.end(), "BP1");
  if (bp1_it == planar_labels.end()) {
    throw std::runtime_error("the planar family up to h = " + format_number(h_planar_end) +
                             " has no branch point");
  }
  const FloquetSpecialPoint& bp1 =
      planar_family.special_points[static_cast<std::size_t>(bp1_it - planar_labels.begin())];
  if (!bp1.located()) throw std::runtime_error("BP1 was not located: " + bp1.message);
  if (!(h_halo_end > bp1.orbit.parameter)) {
    throw std::invalid_argument(
        "h_halo_end must be above BP1's h = " + format_number(bp1.orbit.parameter) + ", got " +
        format_number(h_halo_end));
  }
  const VectorXd reflection = coordinate_reflection(3, kPlane);
  CentreModeFamilyOptions halo_options = base;
  halo_options.continuation.report_parameters =
      evenly(bp1.orbit.parameter + (h_halo_end - bp1.orbit.parameter) / drawn, h_halo_end, drawn);
  std::vector<CentreModeFamily> halos(2);
  run_in_parallel(2, static_cast<int>(args["threads"]), [&](std::size_t k) {
    halos[k] =
        switched_centre_mode_family(*system, saddle, planar, bp1, reflection,
                                    k == 0 ? amplitude : -amplitude, h_halo_end, halo_options);
  });
  for (const CentreModeFamily& h : halos) {
    if (!h.complete) throw std::runtime_error("halo family: " + h.message);
  }
  // North first: the branch whose last orbit reaches farther to z > 0.
  auto north = [](const CentreModeFamily& f) {
    const auto& z = f.family.orbits.back().values.row(kPlane);
    return z.maxCoeff() > -z.minCoeff();
  };
  if (!north(halos[0])) std::swap(halos[0], halos[1]);
  if (!north(halos[0]) || north(halos[1])) {
    throw std::logic_error("the two halo branches are not one north and one south");
  }
  // The mirror check: R x_north(tau) against x_south(tau) on the reported orbits (same h).
  double mirror = 0.0, mirror_period = 0.0;
  const auto& rn = halos[0].family.reported;
  const auto& rs = halos[1].family.reported;
  if (rn.size() != rs.size() || rn.empty()) {
    throw std::logic_error("the halo branches reported " + format_number(rn.size()) + " and " +
                           format_number(rs.size()) + " orbits, expected " + format_number(drawn));
  }
  for (std::size_t k = 0; k < rn.size(); ++k) {
    mirror_period = std::max(mirror_period, std::abs(rn[k].period - rs[k].period) / rn[k].period);
    for (int i = 0; i < samples; ++i) {
      const double tau = static_cast<double>(i) / samples;
      mirror = std::max(
          mirror, (reflection.asDiagonal() * rn[k].at(tau) - rs[k].at(tau)).cwiseAbs().maxCoeff());
    }
  }

  struct Shown {
    const CentreModeFamily* family;
    const PeriodicOrbitProblem* problem;
  };
  const std::vector<Shown> shown = {{&planar_family, &planar_problem},
                                    {&vertical_family, &vertical_problem},
                                    {&halos[0], &planar_problem},
                                    {&halos[1], &planar_problem}};
  const VectorXd z_star = saddle.state();
  auto families_csv = out.csv("families.csv", {"family", "h", "energy", "period", "jacobi",
                                               "max_abs_z", "x_min", "x_max", "trace1", "trace2"});
  auto orbits_csv = out.csv("orbits.csv", {"family", "orbit", "tau", "x", "y", "z"});
  auto special_csv = out.csv("special.csv", {"family", "index", "type", "h", "energy", "period",
                                             "jacobi", "test_value", "located"});
  nlohmann::json families = nlohmann::json::object();
  for (std::size_t f = 0; f < shown.size(); ++f) {
    const CentreModeFamily& fam = *shown[f].family;
    // Multipliers along every orbit, in parallel (a monodromy each).
    const std::vector<PeriodicOrbitSolution>& orbits = fam.family.orbits;
    std::vector<std::vector<double>> traces(orbits.size());
    std::vector<std::array<double, 2>> x_range(orbits.size());
    run_in_parallel(orbits.size(), static_cast<int>(args["threads"]), [&](std::size_t k) {
      traces[k] = fam.multipliers[k].traces;  // the family's, as its special points
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int i = 0; i < samples; ++i) {
        const double x = orbits[k].at(static_cast<double>(i) / samples)[0];
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
      x_range[k] = {z_star[0] + lo, z_star[0] + hi};
    });
    double worst_residual = 0.0, most_z = 0.0;
    for (std::size_t k = 0; k < orbits.size(); ++k) {
      const PeriodicOrbitSolution& o = orbits[k];
      const double e = h_star + o.parameter;
      const double t1 = traces[k].empty() ? NAN : traces[k][0];
      const double t2 = traces[k].size() < 2 ? NAN : traces[k][1];
      families_csv.row({static_cast<double>(f), o.parameter, e, o.period, jacobi(e, mu),
                        max_abs_z(o), x_range[k][0], x_range[k][1], t1, t2});
      worst_residual = std::max(worst_residual, o.residual);
      most_z = std::max(most_z, max_abs_z(o));
    }
    for (std::size_t k = 0; k < fam.family.reported.size(); ++k) {
      const PeriodicOrbitSolution& o = fam.family.reported[k];
      for (int i = 0; i <= samples; ++i) {
        const double tau = static_cast<double>(i) / samples;
        const VectorXd z = z_star + o.at(tau);
        orbits_csv.row({static_cast<double>(f), static_cast<double>(k), tau, z[0], z[1], z[2]});
      }
    }
    const std::vector<std::string> names = labels(fam.special_points);
    nlohmann::json special = nlohmann::json::array();
    for (std::size_t k = 0; k < fam.special_points.size(); ++k) {
      const FloquetSpecialPoint& p = fam.special_points[k];
      const double e = h_star + p.orbit.parameter;
      special_csv.row({static_cast<double>(f), static_cast<double>(k),
                       static_cast<double>(type_index(p.type)), p.orbit.parameter, e,
                       p.orbit.period, jacobi(e, mu), p.test_value, p.located() ? 1.0 : 0.0});
      special.push_back({{"label", names[k]},
                         {"type", to_string(p.type)},
                         {"h", p.orbit.parameter},
                         {"energy", e},
                         {"period", p.orbit.period},
                         {"jacobi", jacobi(e, mu)},
                         {"pair", p.pair},
                         {"traces", p.multipliers.traces},
                         {"test_value", p.test_value},
                         {"located", p.located()},
                         {"location_iterations", p.location_iterations},
                         {"message", p.message}});
    }
    const PeriodicFamilySummary& s = fam.family.summary;
    families[kFamilyNames[f]] = {{"orbits", orbits.size()},
                                 {"drawn", fam.family.reported.size()},
                                 {"h_first", orbits.front().parameter},
                                 {"h_last", orbits.back().parameter},
                                 {"period_first", orbits.front().period},
                                 {"period_last", orbits.back().period},
                                 {"max_abs_z", most_z},
                                 {"worst_residual", worst_residual},
                                 {"complete", fam.complete},
                                 {"stop", to_string(s.stop)},
                                 {"message", fam.message},
                                 {"special_points", special}};
  }
  const double cpu = process_cpu_seconds() - cpu0;

  auto& meta = out.meta();
  meta["description"] =
      "Earth-Moon CR3BP at L1: the planar and vertical Lyapunov families and the north and "
      "south halo families from the planar family's first branch point, in 3-D and as period "
      "against energy with the special points";
  meta["parameters"] = nlohmann::json(args.values);
  meta["model"] = "cr3bp";
  meta["model_parameters"] = to_json(values);
  meta["mu"] = mu;
  meta["L1"] = {
      {"state", std::vector<double>(z_star.data(), z_star.data() + z_star.size())},
      {"energy", h_star},
      {"jacobi", jacobi(h_star, mu)},
      {"omegas", saddle.normal_form.omegas},
      {"lambda", saddle.normal_form.lambda},
      {"linear_periods",
       {{"planar",
         2.0 * std::numbers::pi / saddle.normal_form.omegas[static_cast<std::size_t>(planar - 1)]},
        {"vertical", 2.0 * std::numbers::pi /
                         saddle.normal_form.omegas[static_cast<std::size_t>(vertical - 1)]}}}};
  meta["primaries"] = {{"earth", {-mu, 0.0, 0.0}}, {"moon", {1.0 - mu, 0.0, 0.0}}};
  meta["modes"] = {{"planar", planar}, {"vertical", vertical}};
  meta["families"] = families;
  meta["family_legend"] = {
      {"0", "planar"}, {"1", "vertical"}, {"2", "halo_north"}, {"3", "halo_south"}};
  meta["type_legend"] = {{"0", "branch_point"}, {"1", "period_doubling"}, {"2", "fold"}};
  const double e_bp1 = h_star + bp1.orbit.parameter;
  meta["bp1"] = {{"h", bp1.orbit.parameter},
                 {"energy", e_bp1},
                 {"period", bp1.orbit.period},
                 {"jacobi", jacobi(e_bp1, mu)}};
  meta["halo_mirror"] = {{"amplitude", amplitude},
                         {"orbits_compared", rn.size()},
                         {"max_state_difference", mirror},
                         {"max_relative_period_difference", mirror_period}};
  meta["cpu_seconds"] = cpu;
  std::cout << "BP1: E = " << format_number(e_bp1) << ", T = " << format_number(bp1.orbit.period)
            << "; planar " << planar_family.family.orbits.size() << ", vertical "
            << vertical_family.family.orbits.size() << ", halo " << halos[0].family.orbits.size()
            << " + " << halos[1].family.orbits.size() << " orbits; mirror " << format_number(mirror)
            << "; CPU " << format_number(cpu) << " s\n";
  out.write_meta();
}

}  // namespace

int main(int argc, char** argv) {
  return run_driver(argc, argv, kStudy,
                    "Earth-Moon CR3BP at L1: planar and vertical Lyapunov families, the halo "
                    "families from BP1, period against energy with the special points",
                    {{"h_start", 1e-4},
                     {"h_planar_end", 0.09},
                     {"h_vertical_end", 0.09},
                     {"h_halo_end", 0.05},
                     {"max_step", 0.01},
                     {"amplitude", 1e-3},
                     {"drawn", 10},
                     {"samples", 240},
                     {"threads", 0}},
                    run);
}
