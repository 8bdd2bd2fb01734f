#include "kick_study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "escape/core/equilibrium.hpp"
#include "escape/core/format.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/manifolds/kick_problem.hpp"
#include "escape/manifolds/momentum_from_velocity.hpp"
#include "linear_ball.hpp"

namespace escape::studies {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::VectorXd configuration_of(const ModelEntry& entry, const ParameterValues& values,
                                 const DynamicalSystem& system, const std::string& name) {
  // solve_equilibrium throws (with its summary) when the residual tolerance is not met.
  return solve_equilibrium(system, find_equilibrium(entry, values, name).guess)
      .state.head(system.degrees_of_freedom());
}

std::vector<FlowSample> minimizing_orbit(const DynamicalSystem& system, const MinimumEscapeSpeed& m,
                                         int samples) {
  const double t_end = 1.25 * m.transit_time;
  FlowOptions options;
  options.method = FlowMethod::kDop853;
  for (int k = 0; k + 1 < samples; ++k) {
    options.output_times.push_back(t_end * static_cast<double>(k) /
                                   static_cast<double>(samples - 1));
  }
  options.output_times.push_back(t_end);  // exactly: a rounded last time may overshoot it
  FlowResult flow = integrate(system, m.state, 0.0, t_end, {}, options);
  if (flow.stop != FlowStop::kReachedEnd) {
    throw std::runtime_error("the minimizing orbit stopped early: " + flow.message);
  }
  return std::move(flow.samples);
}

KickCaseResult run_case(const KickCase& k, const KickStudySettings& settings) {
  const double cpu0 = thread_cpu_seconds();
  const ModelEntry& entry = find_model(k.model);
  KickCaseResult r;
  r.values = entry.resolve(k.overrides);
  const std::shared_ptr<const DynamicalSystem> system = entry.make_system(r.values);
  r.start = k.start_equilibrium.empty()
                ? k.start
                : configuration_of(entry, r.values, *system, k.start_equilibrium);

  MinimumEscapeOptions options;
  options.threshold.tolerance = settings.tolerance;
  std::optional<KickProblem> best_problem;
  for (const std::string& name : k.saddles) {
    SaddleKick s;
    s.name = name;
    const Saddle saddle = analyze_saddle(*system, find_equilibrium(entry, r.values, name).guess);
    s.state = saddle.state();
    s.energy = system->hamiltonian(s.state);
    KickOptions kick;
    if (k.far_section_factor != 1.0) {
      kick.half_width =
          k.far_section_factor * std::abs(KickProblem(system, saddle, r.start).rest_xi());
    }
    KickProblem problem(system, saddle, r.start, kick);
    s.minimum = minimum_escape_speed(problem, options);
    if (s.minimum.stop != MinimumStop::kConverged) {
      throw std::runtime_error("the minimum kick across " + name + " did not converge (" +
                               to_string(s.minimum.stop) + "): " + s.minimum.message);
    }
    // A later saddle wins only by more than the speeds' tolerance: mirror-image saddles
    // (the ship's) tie, and the first one listed is kept.
    if (!best_problem ||
        s.minimum.speed < (1.0 - 10.0 * settings.tolerance) * r.saddles[r.best].minimum.speed) {
      r.best = static_cast<int>(r.saddles.size());
      best_problem.emplace(std::move(problem));
    }
    r.saddles.push_back(std::move(s));
  }

  const MinimumEscapeSpeed& m = r.winner().minimum;
  r.scan = scan_threshold_speeds(*best_problem, circle_directions(settings.scan_directions),
                                 options.threshold, /*threads=*/1);
  if (r.scan.failed != 0 || r.scan.minimum < 0) {
    throw std::runtime_error("the scan of " + format_number(settings.scan_directions) +
                             " directions has " + format_number(r.scan.failed) +
                             " failed directions and " + format_number(r.scan.converged) +
                             " converged");
  }
  r.scan_gap = m.speed / r.scan.best().speed - 1.0;
  r.escapes_above = best_problem->classify((1.0 + settings.sharpness) * m.velocity).escaped();
  r.captured_below = best_problem->classify((1.0 - settings.sharpness) * m.velocity).outcome ==
                     EscapeOutcome::kCaptured;
  r.excess_energy = system->hamiltonian(m.state) - r.winner().energy;
  r.orbit = minimizing_orbit(*system, m, settings.orbit_samples);
  r.cpu_seconds = thread_cpu_seconds() - cpu0;
  return r;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

nlohmann::json minimum_json(const MinimumEscapeSpeed& m) {
  nlohmann::json stages = nlohmann::json::array();
  for (const OptimizerStage& s : m.stages) {
    stages.push_back({{"algorithm", s.algorithm},
                      {"evaluations", s.evaluations},
                      {"stop", to_string(s.stop)},
                      {"best_speed", s.best_speed}});
  }
  return {{"speed", m.speed},
          {"direction", vector_json(m.direction)},
          {"velocity", vector_json(m.velocity)},
          {"state", vector_json(m.state)},
          {"transit_time", m.transit_time},
          {"stop", to_string(m.stop)},
          {"evaluations", m.evaluations},
          {"integrations", m.integrations},
          {"stages", stages}};
}

// The box of the study's picture: the starts, the saddles and the minimizing orbits of all
// cases, with a margin.
std::pair<Eigen::Vector2d, Eigen::Vector2d> picture_box(const std::vector<KickCaseResult>& all) {
  Eigen::Vector2d low = all.front().start, high = all.front().start;
  const auto include = [&](const Eigen::Vector2d& q) {
    low = low.cwiseMin(q);
    high = high.cwiseMax(q);
  };
  for (const KickCaseResult& r : all) {
    include(r.start);
    for (const SaddleKick& s : r.saddles) include(s.state.head<2>());
    for (const FlowSample& f : r.orbit) include(f.z.head<2>());
  }
  const Eigen::Vector2d margin = 0.2 * (high - low).cwiseMax(1e-3 * (high - low).maxCoeff());
  return {low - margin, high + margin};
}

}  // namespace

void KickStudySettings::validate() const {
  const auto require = [](bool ok, const std::string& what, double value) {
    if (!ok) throw std::invalid_argument(what + ", got " + format_number(value));
  };
  require(scan_directions >= 720, "scan_directions must be >= 720", scan_directions);
  require(tolerance > 0.0 && tolerance < 1e-3, "tolerance must be in (0, 1e-3)", tolerance);
  require(sharpness > tolerance && sharpness < 0.1, "sharpness must be in (tolerance, 0.1)",
          sharpness);
  require(threads >= 0, "threads must be >= 0 (0: all hardware threads)", threads);
  require(grid_points >= 11, "grid_points must be >= 11", grid_points);
  require(orbit_samples >= 2, "orbit_samples must be >= 2", orbit_samples);
}

std::vector<KickCaseResult> run_kick_cases(const std::vector<KickCase>& cases,
                                           const KickStudySettings& settings) {
  settings.validate();
  std::vector<std::optional<KickCaseResult>> results(cases.size());
  run_in_parallel(
      cases.size(), settings.threads,
      [&](std::size_t i) {
        try {
          results[i] = run_case(cases[i], settings);
        } catch (const std::exception& e) {
          throw std::runtime_error("case " + format_number(static_cast<double>(i)) + " (" +
                                   cases[i].model + ", parameter " +
                                   format_number(cases[i].parameter) + "): " + e.what());
        }
      },
      "cases");
  std::vector<KickCaseResult> out;
  for (std::optional<KickCaseResult>& r : results) out.push_back(std::move(*r));
  return out;
}

void write_kick_study(StudyOutput& out, const std::vector<KickCase>& cases,
                      const std::vector<KickCaseResult>& results,
                      const KickStudySettings& settings) {
  std::size_t saddle_count = 0;
  for (const KickCase& k : cases) saddle_count = std::max(saddle_count, k.saddles.size());
  std::vector<std::string> header = {
      "case",        "sweep",        "parameter",     "saddle",         "speed",   "direction_1",
      "direction_2", "velocity_1",   "velocity_2",    "state_1",        "state_2", "state_3",
      "state_4",     "transit_time", "excess_energy", "energetic_bound"};
  for (std::size_t s = 0; s < saddle_count; ++s) {
    header.push_back("speed_saddle_" + std::to_string(s));
  }
  for (const char* column :
       {"scan_speed", "scan_direction_1", "scan_direction_2", "scan_gap", "escapes_above",
        "captured_below", "evaluations", "integrations", "cpu_seconds"}) {
    header.emplace_back(column);
  }
  CsvWriter table = out.csv("cases.csv", header);
  CsvWriter scan = out.csv("scan.csv", {"case", "direction", "angle", "speed", "stop"});
  CsvWriter orbits = out.csv("orbits.csv", {"case", "t", "q1", "q2"});
  CsvWriter grid = out.csv("grid.csv", {"grid", "q1", "q2", "rest_energy"});

  const auto [low, high] = picture_box(results);
  nlohmann::json listed = nlohmann::json::array();
  nlohmann::json grids = nlohmann::json::array();
  double worst_gap = -std::numeric_limits<double>::infinity();
  double largest_shortfall = 0.0;  // how far NLopt's minimum lies below the scan's
  int sharp = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const KickCase& k = cases[i];
    const KickCaseResult& r = results[i];
    const MinimumEscapeSpeed& m = r.winner().minimum;
    const double index = static_cast<double>(i);
    std::vector<double> row = {index,           static_cast<double>(k.sweep),
                               k.parameter,     static_cast<double>(r.best),
                               m.speed,         m.direction[0],
                               m.direction[1],  m.velocity[0],
                               m.velocity[1],   m.state[0],
                               m.state[1],      m.state[2],
                               m.state[3],      m.transit_time,
                               r.excess_energy, m.threshold.energetic_bound};
    for (std::size_t s = 0; s < saddle_count; ++s) {
      row.push_back(s < r.saddles.size() ? r.saddles[s].minimum.speed : kNaN);
    }
    long integrations = 0;
    for (const SaddleKick& s : r.saddles) integrations += s.minimum.integrations;
    const ThresholdSpeed& best_scan = r.scan.best();
    const bool is_sharp = r.escapes_above && r.captured_below;
    row.insert(row.end(), {best_scan.speed, best_scan.direction[0], best_scan.direction[1],
                           r.scan_gap, r.escapes_above ? 1.0 : 0.0, r.captured_below ? 1.0 : 0.0,
                           static_cast<double>(m.evaluations), static_cast<double>(integrations),
                           r.cpu_seconds});
    table.row(row);
    worst_gap = std::max(worst_gap, r.scan_gap);
    largest_shortfall = std::max(largest_shortfall, -r.scan_gap);
    sharp += is_sharp ? 1 : 0;

    for (std::size_t d = 0; d < r.scan.speeds.size(); ++d) {
      const ThresholdSpeed& t = r.scan.speeds[d];
      scan.row({index, static_cast<double>(d), std::atan2(t.direction[1], t.direction[0]),
                t.converged() ? t.speed : kNaN, static_cast<double>(static_cast<int>(t.stop))});
    }
    for (const FlowSample& f : r.orbit) orbits.row({index, f.t, f.z[0], f.z[1]});

    nlohmann::json saddles = nlohmann::json::array();
    for (const SaddleKick& s : r.saddles) {
      saddles.push_back({{"name", s.name},
                         {"state", vector_json(s.state)},
                         {"energy", s.energy},
                         {"minimum", minimum_json(s.minimum)}});
    }
    nlohmann::json entry = {{"index", i},
                            {"sweep", k.sweep},
                            {"parameter", k.parameter},
                            {"model", k.model},
                            {"overrides", k.overrides},
                            {"parameters", to_json(r.values)},
                            {"start", vector_json(r.start)},
                            {"start_equilibrium", k.start_equilibrium},
                            {"saddles", saddles},
                            {"best_saddle", r.winner().name},
                            {"speed", m.speed},
                            {"scan_speed", best_scan.speed},
                            {"scan_gap", r.scan_gap},
                            {"scan_converged", r.scan.converged},
                            {"scan_no_escape", r.scan.no_escape},
                            {"sharp", is_sharp},
                            {"excess_energy", r.excess_energy},
                            {"cpu_seconds", r.cpu_seconds}};

    if (k.grid) {
      const ModelEntry& model = find_model(k.model);
      const std::shared_ptr<const DynamicalSystem> system = model.make_system(r.values);
      const int n = settings.grid_points;
      const double grid_index = static_cast<double>(grids.size());
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
          const Eigen::Vector2d q =
              low + Eigen::Vector2d(static_cast<double>(a), static_cast<double>(b))
                            .cwiseProduct(high - low) /
                        static_cast<double>(n - 1);
          const MomentumSummary rest = momentum_from_velocity(*system, q, Eigen::VectorXd::Zero(2));
          row = {grid_index, q[0], q[1], rest.converged() ? system->hamiltonian(rest.state) : kNaN};
          grid.row(row);
        }
      }
      grids.push_back({{"case", i},
                       {"low", vector_json(low)},
                       {"high", vector_json(high)},
                       {"points_per_axis", n}});
      entry["grid"] = grids.size() - 1;
    }
    listed.push_back(entry);
  }

  out.meta()["scan_directions"] = settings.scan_directions;
  out.meta()["tolerance"] = settings.tolerance;
  out.meta()["sharpness"] = settings.sharpness;
  out.meta()["threads"] = settings.threads;
  out.meta()["optimizer"] = {{"global", "GN_DIRECT_L"}, {"local", "LN_BOBYQA"}};
  out.meta()["cases"] = listed;
  out.meta()["grids"] = grids;
  out.meta()["case_count"] = cases.size();
  out.meta()["sharp_cases"] = sharp;
  out.meta()["worst_scan_gap"] = worst_gap;
  out.meta()["largest_scan_shortfall"] = largest_shortfall;
  out.meta()["cpu_seconds"] = process_cpu_seconds();
}

int run_kick_driver(int argc, char** argv, const KickStudy& study) {
  return run_driver(
      argc, argv, study.name, study.description, {{"threads", 0}}, [&study](const StudyArgs& args) {
        StudyOutput out(study.name, args.directory);
        KickStudySettings settings;
        settings.threads = static_cast<int>(args["threads"]);
        write_kick_study(out, study.cases, run_kick_cases(study.cases, settings), settings);
        out.meta()["sweeps"] = study.sweeps;
        out.meta()["coordinates"] = study.coordinates;
        out.write_meta();
      });
}

}  // namespace escape::studies
