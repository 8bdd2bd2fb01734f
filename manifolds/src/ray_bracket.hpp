#pragma once
// Internal to the bisection boundary (bisection_boundary.cpp): the search of one ray for a
// transit / non-transit bracket narrowed to the tolerance, on any sample type, so that the
// fixed-size 2-DOF rays and the N-DOF ones run the same arithmetic. A Sample has r (the
// radius along the ray), g (the transit indicator, > 0 transit; -1 where forbidden),
// forbidden and transit(); probe(r) classifies the point at radius r and returns nothing when
// the ray fails (its reason already recorded by the probe). Both searches return false, with
// the reason in *failure or from the probe, when the ray fails; otherwise they set *inside
// (transit) and *outside (non-transit or forbidden) with outside->r - inside->r <= tolerance.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/format.hpp"
#include "escape/manifolds/bisection_boundary.hpp"

namespace escape::detail {

// Completes a bisection boundary from its solved rays (both dimensions): the points, the
// summary's counts on top of the start point's classification (its integrations and
// retries), the per-ray brackets into `details`, the times since `start`, the stop and the
// message. `result` has its reference; the rays are moved from.
void finish_bisection_boundary(std::vector<BisectionRayPoint>& rays,
                               const BisectionOptions& options, int threads,
                               long start_integrations, int start_retries,
                               std::chrono::steady_clock::time_point start, std::clock_t cpu_start,
                               std::shared_ptr<BisectionDetails> details, TransitBoundary* result);

// Classifies the state z of a ray, retrying an orbit still in the neck at the time limit with
// a 4x longer one up to `undecided_retries` times: the transit indicator, or nothing (with
// the classifier's message) when the orbit stays undecided. Counts the integrations, the
// orbits left undecided and the retries.
template <class Neck, class Z>
std::optional<double> classify_with_retries(const Neck& neck, const Z& z, int undecided_retries,
                                            int* integrations, int* undecided, int* retries,
                                            std::string* message) {
  double time_limit = neck.time_limit();
  for (int attempt = 0;; ++attempt) {
    ++*integrations;
    const NeckResult result = neck.classify(z, time_limit);
    if (result.outcome != NeckOutcome::kUndecided) return neck.transit_indicator(result);
    // Only an orbit still in the neck at the time limit can be decided by waiting longer.
    if (result.flow_stop != FlowStop::kReachedEnd || attempt >= undecided_retries) {
      ++*undecided;
      *message = result.message;
      if (attempt > 0) {
        *message += " (after " + format_number(attempt) + (attempt == 1 ? " retry" : " retries") +
                    ", each with a 4x longer time limit than the last, from " +
                    format_number(neck.time_limit()) + ")";
      }
      return std::nullopt;
    }
    ++*retries;
    time_limit *= 4.0;
  }
}

// What to change when an orbit stays undecided (appended to the message).
inline std::string undecided_hint(double half_width) {
  return "; an orbit still in the neck at the time limit: raise the time limit (escape "
         "boundary --time-limit), or narrow the neck (--neck-width, now " +
         format_number(half_width) + ") if the orbits are captured in a well inside it";
}

// The paper's method: grow the bracket from initial_radius by `expansion`, then bisect.
template <class Sample, class Probe>
bool bisect_bracket(const BisectionOptions& options, const Sample& center, Probe&& probe,
                    Sample* inside, Sample* outside, std::string* failure) {
  Sample lo = center;
  Sample hi;
  double r = options.initial_radius;
  for (int expansions = 0;; ++expansions) {
    const std::optional<Sample> s = probe(r);
    if (!s) return false;
    if (!s->transit()) {
      hi = *s;
      break;
    }
    lo = *s;
    r *= options.expansion;
    if (expansions + 1 > options.max_expansions) {
      *failure = "no non-transit point found along the ray up to radius " + format_number(r);
      return false;
    }
  }
  while (hi.r - lo.r > options.tolerance) {
    const double mid = 0.5 * (lo.r + hi.r);
    const std::optional<Sample> s = probe(mid);
    if (!s) return false;
    (s->transit() ? lo : hi) = *s;
  }
  *inside = lo;
  *outside = hi;
  return true;
}

// The secant estimate of the boundary from the two latest samples of one side.
template <class Sample>
std::optional<double> one_sided_secant(const std::vector<Sample>& side) {
  if (side.size() < 2) return std::nullopt;
  const Sample& p = side[side.size() - 1];
  const Sample& q = side[side.size() - 2];
  if (p.g == q.g) return std::nullopt;
  const double estimate = p.r - p.g * (p.r - q.r) / (p.g - q.g);
  if (!std::isfinite(estimate)) return std::nullopt;
  return estimate;
}

// Bracket near initial_radius, then narrow it with the one-sided secant
// (bisection_boundary.hpp).
template <class Sample, class Probe>
bool secant_bracket(const BisectionOptions& options, const Sample& center, Probe&& probe,
                    Sample* inside, Sample* outside, std::string* failure) {
  const double tol = options.tolerance;
  std::vector<Sample> inside_side, outside_side;  // in the order found; forbidden points left out
  auto record = [&](const Sample& s) {
    if (s.forbidden) return;
    (s.transit() ? inside_side : outside_side).push_back(s);
  };

  const double r0 = options.initial_radius;
  std::optional<Sample> first = probe(r0);
  if (!first) return false;
  record(*first);
  Sample a, b;  // a transit, b outside, a.r < b.r
  double step = options.bracket_step * r0;
  if (first->transit()) {
    a = *first;
    for (int expansions = 0;; ++expansions) {
      if (expansions >= options.max_expansions) {
        *failure = "no non-transit point found along the ray up to radius " + format_number(a.r);
        return false;
      }
      const double r = a.r + step;
      const std::optional<Sample> s = probe(r);
      if (!s) return false;
      record(*s);
      if (!s->transit()) {
        b = *s;
        break;
      }
      a = *s;
      step *= 2.0;
    }
  } else {
    b = *first;
    while (true) {
      const double r = b.r - step;
      if (r <= 0.0) {
        a = center;
        break;
      }
      const std::optional<Sample> s = probe(r);
      if (!s) return false;
      record(*s);
      if (s->transit()) {
        a = *s;
        break;
      }
      b = *s;
      step *= 2.0;
    }
  }

  double width_mark = b.r - a.r;  // the bracket must halve at least every few steps
  int stalled = 0;
  for (int iteration = 0; b.r - a.r > tol; ++iteration) {
    if (iteration > 400) {
      *failure = "the bracket did not shrink to the tolerance in 400 steps";
      return false;
    }
    const double width = b.r - a.r;
    const bool a_nearer = b.forbidden || std::abs(a.g) <= std::abs(b.g);
    std::optional<double> estimate = one_sided_secant(a_nearer ? inside_side : outside_side);
    if (!estimate && !b.forbidden) estimate = a.r - a.g * (b.r - a.r) / (b.g - a.g);
    double x = 0.5 * (a.r + b.r);
    if (estimate && *estimate > a.r && *estimate < b.r && stalled < 3 && width > 2.0 * tol) {
      // Step just past the estimate towards the farther end, so that a good estimate
      // moves that end to within the tolerance of the boundary.
      const bool farther_b = b.r - *estimate > *estimate - a.r;
      x = *estimate + (farther_b ? 0.45 : -0.45) * tol;
      x = std::clamp(x, a.r + 0.5 * tol, b.r - 0.5 * tol);
    }
    const std::optional<Sample> s = probe(x);
    if (!s) return false;
    record(*s);
    (s->transit() ? a : b) = *s;
    if (b.r - a.r <= 0.5 * width_mark) {
      width_mark = b.r - a.r;
      stalled = 0;
    } else {
      ++stalled;
    }
  }
  *inside = a;
  *outside = b;
  return true;
}

}  // namespace escape::detail
