#include "escape/manifolds/manifold_boundary_family.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "escape/core/format.hpp"
#include "escape/manifolds/boundary_comparison.hpp"
#include "planar_transit.hpp"

namespace escape {
namespace {

struct Attempt {
  bool ok = false;
  std::string failure;
  ManifoldFamilyMember member;
};

Attempt attempt_member(const ManifoldFamilyBuilder& builder, double parameter,
                       const ManifoldFamilyOptions& options,
                       const std::optional<Eigen::Vector2d>& guess, long* integrations) {
  Attempt a;
  a.member.parameter = parameter;
  const std::string at = " at " + format_number(parameter);
  try {
    const TransitProblem problem = builder(parameter);
    if (!problem.reaches_section()) {
      a.failure = "no linear trace" + at + ": " +
                  detail::require_planar_form(problem, "the manifold boundary family")
                      .linear_trace(8)
                      .reason;
      return a;
    }
    ManifoldBoundaryOptions boundary_options = options.boundary;
    boundary_options.start_guess = guess;
    // The warm start is the flights' start point (b, s): the members fly from the graph.
    boundary_options.start_surface = StartSurface::kQuadraticGraph;
    a.member.boundary = stable_manifold_boundary(problem, boundary_options);
    const ManifoldBoundarySummary& s = a.member.boundary.manifold->summary;
    *integrations += s.integrations;
    if (!s.closed) {
      a.failure = "no closed boundary" + at + ": " + s.trace_message;
      for (const auto& p : a.member.boundary.points) {
        if (!p.ok) {
          a.failure += "; ray " + format_number(p.angle) + ": " + p.failure;
          break;
        }
      }
      return a;
    }
    const Ellipse2& reference =
        detail::require_planar_form(problem, "the manifold boundary family").reference();
    a.member.reference = reference;
    a.member.linear_area = reference.area();
    std::vector<double> radii;
    for (const auto& w : normalize(a.member.boundary.curve(), reference)) {
      radii.push_back(w.norm());
    }
    a.member.area = ray_area(radii, reference);
    a.ok = true;
  } catch (const std::invalid_argument& e) {
    a.failure = "the problem" + at + " was rejected: " + e.what();
  }
  return a;
}

// The start point (b, s) at `parameter`, extrapolated linearly from the last two members
// start points (found the same way, so on the same branch of the curve in (b, s)).
std::optional<Eigen::Vector2d> predict(const std::vector<ManifoldFamilyMember>& members,
                                       double parameter) {
  if (members.empty()) return std::nullopt;
  const auto start_of = [](const ManifoldFamilyMember& m) {
    const ManifoldBoundarySummary& s = m.boundary.manifold->summary;
    return Eigen::Vector2d(s.start_azimuth, s.start_scale);
  };
  const ManifoldFamilyMember& last = members.back();
  const Eigen::Vector2d y1 = start_of(last);
  if (members.size() < 2) return y1;
  const ManifoldFamilyMember& before = members[members.size() - 2];
  Eigen::Vector2d dy = y1 - start_of(before);
  dy[0] = std::remainder(dy[0], 2.0 * std::numbers::pi);
  const Eigen::Vector2d y =
      y1 + (parameter - last.parameter) / (last.parameter - before.parameter) * dy;
  return y[1] > 0.0 && y.allFinite() ? y : y1;
}

}  // namespace

bool ManifoldFamilyOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (parameters.empty()) return fail("parameters must hold at least one value");
  for (double p : parameters) {
    if (!std::isfinite(p)) return fail("parameters must be finite, got " + format_number(p));
  }
  if (parameters.size() >= 2) {
    const bool up = parameters[1] > parameters[0];
    for (std::size_t i = 1; i < parameters.size(); ++i) {
      if (!(up ? parameters[i] > parameters[i - 1] : parameters[i] < parameters[i - 1])) {
        return fail("parameters must be strictly monotone, got " +
                    format_number(parameters[i - 1]) + " then " + format_number(parameters[i]));
      }
    }
    if (std::isfinite(beyond) &&
        (up ? !(beyond > parameters.back()) : !(beyond < parameters.back()))) {
      return fail("beyond must lie past the last parameter, in the same direction, got " +
                  format_number(beyond));
    }
  }
  if (std::isinf(beyond)) return fail("beyond must be finite or NaN (off)");
  if (!(min_step > 0.0)) return fail("min_step must be > 0, got " + format_number(min_step));
  if (max_members < 1) return fail("max_members must be >= 1");
  return boundary.IsValid(error);
}

std::string ManifoldFamilySummary::BriefReport() const {
  std::ostringstream out;
  out << "manifold family: " << members << " members (" << failed_attempts << " failed attempts, "
      << warm_starts << " warm starts), " << integrations << " variational shots, "
      << (completed ? "completed" : "NOT completed") << "; " << message;
  if (std::isfinite(last_ok)) {
    out << "; boundary exists up to " << format_number(last_ok) << ", not at "
        << format_number(first_failed);
  }
  out << "; " << wall_seconds << " s";
  return out.str();
}

std::string to_string(ManifoldFamilyStop stop) {
  switch (stop) {
    case ManifoldFamilyStop::kCompleted:
      return "completed";
    case ManifoldFamilyStop::kReachedBeyond:
      return "reached beyond";
    case ManifoldFamilyStop::kBoundaryEnds:
      return "the boundary ends";
    case ManifoldFamilyStop::kStoppedShort:
      return "stopped short";
    case ManifoldFamilyStop::kFirstMemberFailed:
      return "the first member failed";
    case ManifoldFamilyStop::kMaxMembers:
      return "max members";
  }
  return "unknown";
}

ManifoldFamily continue_manifold_boundary(const ManifoldFamilyBuilder& builder,
                                          const ManifoldFamilyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("continue_manifold_boundary: " + error);
  if (!builder) throw std::invalid_argument("continue_manifold_boundary: no builder");
  const auto start = std::chrono::steady_clock::now();
  ManifoldFamily family;
  ManifoldFamilySummary& summary = family.summary;
  int attempts = 0;
  std::string last_failure;

  // One attempt at p; true if accepted.
  auto try_at = [&](double p, bool requested) {
    ++attempts;
    const std::optional<Eigen::Vector2d> guess = predict(family.members, p);
    Attempt a = attempt_member(builder, p, options, guess, &summary.integrations);
    if (!a.ok) {
      ++summary.failed_attempts;
      last_failure = a.failure;
      return false;
    }
    a.member.requested = requested;
    if (a.member.boundary.manifold->summary.started_from_guess) ++summary.warm_starts;
    family.members.push_back(std::move(a.member));
    ++summary.members;
    return true;
  };
  auto finish = [&](ManifoldFamilyStop stop, const std::string& why) {
    summary.stop = stop;
    summary.message = why;
    summary.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return family;
  };
  auto out_of_attempts = [&] { return attempts >= options.max_members; };

  // The requested members, halving the step towards a target where a member fails.
  for (double target : options.parameters) {
    double p = target;
    while (true) {
      if (out_of_attempts())
        return finish(ManifoldFamilyStop::kMaxMembers,
                      "max members (" + format_number(options.max_members) + ")");
      if (try_at(p, p == target)) {
        if (p == target) break;
        p = target;
        continue;
      }
      if (family.members.empty()) {
        return finish(ManifoldFamilyStop::kFirstMemberFailed,
                      "the first member failed: " + last_failure);
      }
      const double last = family.members.back().parameter;
      if (std::abs(p - last) / 2.0 < options.min_step) {
        summary.last_ok = last;
        summary.first_failed = p;
        summary.failure = last_failure;
        return finish(ManifoldFamilyStop::kStoppedShort,
                      "stopped before " + format_number(target) + ": " + last_failure);
      }
      p = last + 0.5 * (p - last);
    }
  }
  summary.completed = true;
  if (!std::isfinite(options.beyond)) return finish(ManifoldFamilyStop::kCompleted, "completed");

  // Past the last member: growing steps until a member fails, then bisection of the bracket.
  const double direction = options.beyond > options.parameters.back() ? 1.0 : -1.0;
  double step =
      options.parameters.size() >= 2
          ? std::abs(options.parameters.back() - options.parameters[options.parameters.size() - 2])
          : 16.0 * options.min_step;
  while (true) {
    if (out_of_attempts())
      return finish(ManifoldFamilyStop::kMaxMembers,
                    "max members (" + format_number(options.max_members) + ")");
    const double last = family.members.back().parameter;
    double p = last + direction * step;
    if (direction * (p - options.beyond) >= 0.0) p = options.beyond;
    if (try_at(p, false)) {
      if (p == options.beyond)
        return finish(ManifoldFamilyStop::kReachedBeyond,
                      "reached beyond = " + format_number(p) + " without a failure");
      step *= 2.0;
      continue;
    }
    double bad = p;
    while (std::abs(bad - family.members.back().parameter) > options.min_step) {
      if (out_of_attempts())
        return finish(ManifoldFamilyStop::kMaxMembers,
                      "max members (" + format_number(options.max_members) + ")");
      const double mid = 0.5 * (bad + family.members.back().parameter);
      if (!try_at(mid, false)) bad = mid;
    }
    summary.last_ok = family.members.back().parameter;
    summary.first_failed = bad;
    summary.failure = last_failure;
    return finish(ManifoldFamilyStop::kBoundaryEnds, "the boundary stops existing past " +
                                                         format_number(summary.last_ok) + ": " +
                                                         summary.failure);
  }
}

}  // namespace escape
