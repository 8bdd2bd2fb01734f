#pragma once
// The JSON of a transit boundary (manifolds/transit_boundary.hpp) as `escape boundary` prints
// it and escape.boundary returns it in Python: the same keys for a model of any number of
// degrees of freedom (docs/cli.md, "escape boundary: the JSON").

#include <string>

#include "escape/cli/json.hpp"
#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/transit_boundary.hpp"

namespace escape::cli {

// A point found: {direction, radius, point, state}.
Json json_boundary_point(const BoundaryPoint& point);

// {rays, rays_ok, rays_failed, integrations, undecided, retries, wall_time, cpu_time, threads,
// tolerance, stop}; tolerance null for the methods without one (linear, ellipsoid).
Json json_boundary_summary(const TransitBoundary& boundary);

// Adds the method's neck (bisection), the points found (the ellipsoid's by their angle), the
// summary, the method's own object (manifold or ellipsoid) and failed_rays, each
// {direction, reason}.
void add_boundary_points(const TransitBoundary& boundary, Json* out);

// {center, semi_axes (largest first), axes (unit, in that order), volume}, in every dimension
// (an ellipse's angle is that of axes[0], its area the volume).
Json json_ellipsoid(const HyperEllipsoid& ellipsoid);

// {empty, json_ellipsoid's keys, toward_saddle_fraction} (with reason, and the others null,
// when empty).
Json json_linear_trace(const ReferenceTrace& trace);

}  // namespace escape::cli
