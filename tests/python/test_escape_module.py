"""The Python module escape: the catalogue, the computations against the command-line tool,
the checks they share, the errors, Ctrl-C, the GIL, and the worked example against the study
it redraws.

    PYTHONPATH=<build>/python ESCAPE_SOURCE_DIR=<source> python3 -m unittest test_escape_module
"""

import json
import os
import math
import pathlib
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np

import escape

SOURCE = pathlib.Path(os.environ.get("ESCAPE_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BALL = {"omega": 1, "c_d": 0.5}
SUN_JUPITER = {"preset": "sun-jupiter", "drag": "internal", "c_h": 1e-3}


def section_points(boundary):
    """The free coordinates of a boundary's points (escape.boundary or the tool's JSON)."""
    return np.array([p["point"] for p in boundary["points"]])


class Catalogue(unittest.TestCase):
    def test_models_include_the_three_dof_ones(self):
        names = {m["name"]: m for m in escape.models()}
        for name in ("ball", "arch", "ship", "pcr3bp", "cr3bp", "rotating_saddle"):
            self.assertIn(name, names)
        self.assertEqual(names["cr3bp"]["degrees_of_freedom"], 3)
        self.assertEqual(names["cr3bp"]["coordinates"], ["x", "y", "z", "px", "py", "pz"])
        drag = next(p for p in names["pcr3bp"]["parameters"] if p["name"] == "drag")
        self.assertEqual(drag["choices"], ["none", "internal", "external"])

    def test_equilibria_have_guesses_of_the_model_size(self):
        for e in escape.equilibria("cr3bp", {"preset": "earth-moon"}):
            self.assertEqual(e["guess"].shape, (6,))


class AgainstTheTool(unittest.TestCase):
    def test_linearize_is_the_tools(self):
        py = escape.linearize("cr3bp", {"preset": "earth-moon"}, "L1")
        cli = escape.command("linearize", model="cr3bp", set={"preset": "earth-moon"},
                             equilibrium="L1")
        self.assertEqual(py["lambda"], cli["lambda"])
        np.testing.assert_array_equal(py["omegas"], cli["omegas"])
        self.assertIsInstance(py["C"], np.ndarray)
        self.assertEqual(py["C"].shape, (6, 6))
        np.testing.assert_allclose(py["C"], cli["C"], rtol=0, atol=1e-15)
        self.assertLess(py["symplectic_error"], 1e-12)
        # The damped spectrum has the tool's keys and numbers.
        self.assertEqual(list(py["damped"]), list(cli["damped"]))
        for key in ("type", "saddle", "damped", "beta1", "beta2", "stable_real"):
            self.assertEqual(py["damped"][key], cli["damped"][key], key)
        np.testing.assert_array_equal(py["damped"]["unstable_left"], cli["damped"]["unstable_left"])

    def test_transition_trace_is_the_tools_in_two_and_three_dof(self):
        for model, parameters, equilibrium, section, energy in (
                ("ball", BALL, "saddle", "dx=-0.02", 0.01),
                ("cr3bp", {"preset": "sun-jupiter", "drag": "internal", "c_h": 1e-3}, "L1",
                 "dx=-0.01", 1e-4),
                ("rotating_saddle", {"c": 0.1}, "saddle", "dx=-0.2", 0.01)):
            py = escape.transition(model, parameters, equilibrium, energy=energy,
                                   section=section, points=32)
            cli = escape.command("transition", model=model, set=parameters,
                                 equilibrium=equilibrium, energy=energy, section=section,
                                 points=32)
            # One transit problem and one trace behind both: the same numbers.
            np.testing.assert_array_equal(py["semi_axes"], cli["trace"]["semi_axes"])
            np.testing.assert_array_equal(py["center"], cli["trace"]["center"])
            np.testing.assert_array_equal(py["axes"], np.array(cli["trace"]["axes"]).T)
            np.testing.assert_array_equal(py["points"], cli["trace"]["points"])
            self.assertEqual(py["volume"], cli["trace"]["volume"])
            self.assertEqual(py["kind"], cli["kind"])
            self.assertEqual(py["free_coordinates"], cli["section"]["free_coordinates"])
            # The sampled points lie on the ellipsoid.
            for x in py["points"]:
                d = x - py["center"]
                self.assertAlmostEqual(d @ py["shape"] @ d, 1.0, delta=1e-9)

    def test_bisection_boundary_is_the_tools(self):
        py = escape.boundary("ball", BALL, energy=0.01, section="dx=-0.02",
                             method="bisection", rays=16, threads=1)
        cli = escape.command("boundary", model="ball", set=BALL, energy=0.01,
                             section="dx=-0.02", method="bisection", rays=16)
        self.assertEqual(py["summary"]["stop"], "complete")
        self.assertEqual(section_points(py).shape, (16, 2))
        np.testing.assert_allclose(section_points(py), section_points(cli), rtol=0, atol=1e-14)
        for key in ("summary", "failed_rays", "linear_trace"):
            self.assertEqual(set(py[key]) if isinstance(py[key], dict) else len(py[key]),
                             set(cli[key]) if isinstance(cli[key], dict) else len(cli[key]), key)

    def test_boundary_has_the_same_fields_in_two_and_three_degrees_of_freedom(self):
        for method in ("bisection", "manifold", "linear"):
            with self.subTest(method=method):
                tol = None if method == "linear" else 1e-8
                two = escape.boundary("ball", BALL, energy=0.01, section="dx=-0.02",
                                      method=method, rays=8, tol=tol)
                three = escape.boundary("cr3bp", SUN_JUPITER, "L1", energy=1e-4,
                                        section="dx=-0.01", method=method, rays=8, tol=tol)
                self.assertEqual((two["degrees_of_freedom"], three["degrees_of_freedom"]), (2, 3))
                self.assertEqual(set(two), set(three))
                for key in ("summary", "linear_trace"):
                    self.assertEqual(set(two[key]), set(three[key]), key)
                self.assertEqual(set(two["points"][0]), {"direction", "radius", "point", "state"})
                self.assertEqual(set(two["points"][0]), set(three["points"][0]))
                self.assertEqual(two["points"][0]["point"].shape, (2,))
                self.assertEqual(three["points"][0]["point"].shape, (4,))
                self.assertEqual(three["points"][0]["state"].shape, (6,))
                # The tool's fields by the tool's names, in 3 DOF too.
                cli = escape.command("boundary", model="cr3bp", set=SUN_JUPITER,
                                     equilibrium="L1", energy=1e-4, section="dx=-0.01",
                                     method=method, rays=8, tol=tol, quiet=True)
                for key in ("summary", "linear_trace"):
                    self.assertEqual(set(three[key]), set(cli[key]), key)
                np.testing.assert_array_equal(section_points(three), section_points(cli))

    def test_the_ellipsoid_in_three_degrees_of_freedom_is_the_tools(self):
        # The nonlinear transition ellipsoid needs a damped saddle: the spatial problem with
        # internal drag. Native and tool give the same meridian points on the section.
        damped = {"preset": "sun-jupiter", "drag": "internal", "c_h": 0.1}
        arguments = dict(energy=1e-4, section="dx=-0.01")
        three = escape.boundary("cr3bp", damped, "L1", method="ellipsoid", rays=8, **arguments)
        self.assertEqual(three["degrees_of_freedom"], 3)
        self.assertEqual(three["summary"]["rays_ok"], 8)
        saddle_x = escape.linearize("cr3bp", damped, "L1")["state"][0]
        for p in three["points"]:
            self.assertEqual(p["state"].shape, (6,))
            self.assertAlmostEqual(p["state"][0], saddle_x - 0.01, delta=1e-12)
        cli = escape.command("boundary", model="cr3bp", set=damped, equilibrium="L1",
                             method="ellipsoid", rays=8, no_worst_case=True, quiet=True,
                             **arguments)
        np.testing.assert_array_equal(section_points(three), section_points(cli))

    def test_continuation_through_the_command(self):
        branch = escape.continue_equilibrium("pcr3bp", {"drag": "external"}, "L1", "c_h", 0.05)
        self.assertEqual(branch["summary"]["stop_reason"], "target reached")
        self.assertAlmostEqual(branch["points"][-1]["c_h"], 0.05, delta=1e-12)

    def test_continuation_of_a_spatial_model_stays_in_its_plane(self):
        # The spatial CR3BP's L1 with external drag: z = pz = 0 all along, (x, y, px, py)
        # the planar model's at the same c_h, and the saddle's centre frequencies both listed.
        spatial = escape.continue_equilibrium("cr3bp", {"drag": "external"}, "L1", "c_h", 0.1)
        planar = escape.continue_equilibrium("pcr3bp", {"drag": "external"}, "L1", "c_h", 0.1)
        self.assertEqual(spatial["summary"]["stop_reason"], "target reached")
        self.assertEqual(spatial["state_names"], ["x", "y", "z", "px", "py", "pz"])
        self.assertEqual(len(spatial["points"]), len(planar["points"]))
        for s, p in zip(spatial["points"], planar["points"]):
            self.assertAlmostEqual(s["c_h"], p["c_h"], delta=1e-12)
            self.assertEqual(s["state"].shape, (6,))
            np.testing.assert_allclose(s["state"][[2, 5]], 0.0, rtol=0, atol=1e-14)
            np.testing.assert_allclose(s["state"][[0, 1, 3, 4]], p["state"], rtol=0, atol=1e-10)
            self.assertAlmostEqual(s["saddle"]["lambda"], p["saddle"]["lambda"], delta=1e-10)
            self.assertEqual(len(s["saddle"]["omegas"]), 2)
            self.assertLess(min(abs(w - p["saddle"]["omega_p"]) for w in s["saddle"]["omegas"]),
                            1e-10)
            self.assertNotIn("omegas", p["saddle"])


class AThreeDofPlugin(unittest.TestCase):
    """A 3-DOF plugin (tests/plugins/tilted_saddle_3d.cpp) through the module, against its
    closed forms: at tilt f the saddle sits at f = alpha x - beta x^3 with lambda =
    sqrt(alpha - 3 beta x^2) and centre frequencies sqrt(omega^2 + epsilon x^2); Q = -c p
    damps each mode on its own; without damping the tube's trace is the 3-sphere of
    centre-mode energy h."""

    @classmethod
    def setUpClass(cls):
        path = os.environ.get("ESCAPE_TILTED_SADDLE_3D_PLUGIN")
        if not path:
            raise AssertionError("ESCAPE_TILTED_SADDLE_3D_PLUGIN is not set (ctest sets it)")
        cls.models = escape.load_plugin(path)

    def test_linearize_transition_boundary_and_continue(self):
        self.assertEqual(self.models, ["tilted_saddle_3d"])
        c = 0.3
        lin = escape.linearize("tilted_saddle_3d", {"alpha": 2, "c": c}, "saddle")
        self.assertAlmostEqual(lin["lambda"], math.sqrt(2.0), delta=1e-14)
        np.testing.assert_allclose(lin["omegas"], [1.5, 2.5], rtol=1e-14)
        damped = lin["damped"]
        # The keys of `escape linearize`'s damped object, in every dimension.
        self.assertEqual(list(damped), ["type", "saddle", "damped", "beta1", "beta2", "stable_real",
                                        "foci", "description", "unstable_left", "stable_left",
                                        "unstable", "stable"])
        self.assertTrue(damped["saddle"])
        self.assertAlmostEqual(damped["beta1"], (-c + math.sqrt(c * c + 8.0)) / 2.0, delta=1e-13)
        self.assertEqual(len(damped["foci"]), 2)
        for focus in damped["foci"]:
            self.assertAlmostEqual(focus.real, -c / 2.0, delta=1e-13)
        self.assertEqual(sorted(round(f.imag, 12) for f in damped["foci"]),
                         [round(math.sqrt(w * w - c * c / 4.0), 12) for w in (1.5, 2.5)])
        self.assertEqual(damped["unstable_left"].shape, (6,))

        h = 0.01
        trace = escape.transition("tilted_saddle_3d", {}, "saddle", energy=h, section="dx=-0.05",
                                  points=16)
        self.assertEqual(trace["kind"], "tube")
        r = math.sqrt(2.0 * h)
        np.testing.assert_allclose(trace["semi_axes"], [r, r, r / 1.5, r / 2.5], rtol=1e-12)

        # Bisection and the stable manifold on the same 16 directions of the damped problem.
        radii = {}
        for method in ("bisection", "manifold"):
            b = escape.boundary("tilted_saddle_3d", {"c": 0.1}, "saddle", energy=h,
                                section="dx=-0.05", method=method, rays=16)
            self.assertEqual(b["degrees_of_freedom"], 3)
            self.assertEqual(b["summary"]["rays_ok"], 16)
            radii[method] = np.array([p["radius"] for p in b["points"]])
        np.testing.assert_allclose(radii["manifold"], radii["bisection"], atol=1e-8)
        self.assertLess(np.max(np.abs(radii["bisection"] - 1.0)), 1e-2)

        family = escape.continue_equilibrium("tilted_saddle_3d", {}, "saddle", "f", 0.3)
        self.assertAlmostEqual(family["points"][-1]["f"], 0.3, delta=1e-12)
        for point in family["points"]:
            x = point["state"][0]
            self.assertAlmostEqual(point["f"], x - x ** 3, delta=1e-10)
            self.assertAlmostEqual(point["saddle"]["lambda"], math.sqrt(1.0 - 3.0 * x * x),
                                   delta=1e-10)
            np.testing.assert_allclose(point["saddle"]["omegas"],
                                       [math.sqrt(w * w + 0.5 * x * x) for w in (1.5, 2.5)],
                                       rtol=1e-10)


class Errors(unittest.TestCase):
    def test_library_errors_carry_the_library_message(self):
        with self.assertRaises(ValueError) as raised:
            escape.linearize("pcr3bp", {"mu": 0.9})
        self.assertIn("mu", str(raised.exception))
        self.assertIn("0.9", str(raised.exception))
        with self.assertRaises(ValueError) as raised:
            escape.linearize("no_such_model")
        self.assertIn("ball", str(raised.exception))  # lists the valid names
        with self.assertRaises(ValueError) as raised:
            escape.transition("cr3bp", energy=1e-4, section="pz=0")
        self.assertIn("valid coordinates: x, y, z (or dx, dy, dz)", str(raised.exception))

    def test_a_truncated_plugin_is_refused_not_loaded(self):
        # dlopen of a truncated library is a SIGBUS that would end the interpreter.
        library = pathlib.Path(escape._escape.__file__).read_bytes()
        with tempfile.TemporaryDirectory() as directory:
            cut = pathlib.Path(directory) / "cut.so"
            cut.write_bytes(library[:3000])
            with self.assertRaises(RuntimeError) as raised:
                escape.load_plugin(str(cut))
        self.assertIn("not a shared library that can be loaded: it is truncated",
                      str(raised.exception))

    def test_the_tools_errors_and_usage_errors(self):
        with self.assertRaises(escape.UsageError):
            escape.command("transition", model="ball", no_such_option=1)
        with self.assertRaises(ValueError) as raised:
            escape.command("impulse", model="rotating_saddle", at="x=0,y=0,z=0")
        self.assertIn("is conservative for these parameters", str(raised.exception))

    def test_impulse_in_three_degrees_of_freedom(self):
        # The spatial CR3BP at z = 0 kicks like the planar one: the same speed, no z velocity,
        # the same keys with vectors of N entries.
        drag = {"drag": "internal", "c_h": 0.01}
        planar = escape.command("impulse", model="pcr3bp", set=drag, equilibrium="L1",
                                at="x=0.92,y=0", quiet=True)
        spatial = escape.command("impulse", model="cr3bp", set=drag, equilibrium="L1",
                                 at="x=0.92,y=0,z=0", quiet=True)
        self.assertEqual(set(spatial), set(planar))
        self.assertAlmostEqual(spatial["speed"], planar["speed"], delta=1e-9 * planar["speed"])
        self.assertEqual(len(spatial["velocity"]), 3)
        self.assertEqual(len(spatial["state"]), 6)
        self.assertLess(abs(spatial["velocity"][2]), 1e-6 * planar["speed"])


def cli_transition(energy, section="dx=-0.02", **options):
    return escape.command("transition", model="ball", set=BALL, energy=energy, section=section,
                          **options)


class TheToolsChecks(unittest.TestCase):
    """Both front ends get the library's checks and answer the same."""

    def test_an_energy_out_of_the_models_scale_is_refused_naming_it(self):
        for energy in (1e308, 1.7e308):
            for run in (lambda: escape.transition("ball", BALL, energy=energy, section="dx=-0.02"),
                        lambda: cli_transition(energy)):
                with self.assertRaises(ValueError) as raised:
                    run()
                message = str(raised.exception)
                self.assertIn(f"energy {energy:g}: ", message)
                self.assertIn("is not a finite number", message)

    def test_a_tiny_energy_gives_the_empty_trace_in_both(self):
        py = escape.transition("ball", BALL, energy=1e-320, section="dx=-0.02")
        cli = cli_transition(1e-320)
        self.assertTrue(py["empty"])
        self.assertTrue(cli["trace"]["empty"])
        for reason in (py["reason"], cli["trace"]["reason"]):
            self.assertIn("no transit through", reason)
            self.assertIn("1e-320", reason)
        self.assertTrue(all(math.isfinite(a) and a > 0 for a in cli["configuration"]["semi_axes"]))
        # Through the saddle the trace would have an infinite shape: refused by both.
        for run in (lambda: escape.transition("ball", BALL, energy=1e-320, section="dx=0"),
                    lambda: cli_transition(1e-320, section="dx=0")):
            with self.assertRaisesRegex(ValueError, "energy 1e-320: .* is not a finite number"):
                run()

    def test_bad_energies_points_and_sections_are_refused_alike(self):
        cases = [dict(energy=e) for e in (0, -1, float("nan"), float("inf"))]
        cases += [dict(energy=0.01, points=p) for p in (2, 0, -1, 10**9)]
        cases += [dict(energy=0.01, section=s) for s in ("dz=0.1", "q=1", "dx", "dx=abc",
                                                         "dpx=0.1", "")]
        for case in cases:
            with self.subTest(**case):
                arguments = dict(energy=0.01, section="dx=-0.02", points=64) | case
                with self.assertRaises(ValueError) as py:
                    escape.transition("ball", BALL, **arguments)
                with self.assertRaises(ValueError) as cli:
                    escape.command("transition", model="ball", set=BALL, **arguments)
                for raised, name in ((py, ""), (cli, "--")):
                    message = str(raised.exception)
                    if "energy" in case and case["energy"] != 0.01:
                        self.assertIn(name + "energy must be a finite number > 0", message)
                        self.assertIn(f"got {case['energy']:g}", message)
                    elif "points" in case:
                        self.assertIn(name + "points must be", message)
                        self.assertIn(f"got {case['points']}", message)
                    else:
                        self.assertTrue(message, message)
                self.assertNotIsInstance(cli.exception, escape.UsageError)

    def test_the_defaults_are_the_tools(self):
        arguments = dict(energy=0.01, section="dx=-0.02")
        py = escape.boundary("ball", BALL, method="linear", **arguments)
        cli = escape.command("boundary", model="ball", set=BALL, method="linear", **arguments)
        self.assertEqual(section_points(py).shape, (128, 2))
        self.assertEqual(cli["summary"]["rays"], 128)
        np.testing.assert_allclose(section_points(py), section_points(cli), rtol=0, atol=1e-15)
        py = escape.boundary("ball", BALL, method="bisection", rays=8, **arguments)
        cli = escape.command("boundary", model="ball", set=BALL, method="bisection", rays=8,
                             **arguments)
        self.assertEqual(py["summary"]["tolerance"], cli["summary"]["tolerance"])
        self.assertEqual(py["summary"]["tolerance"], 1e-10)
        np.testing.assert_allclose(section_points(py), section_points(cli), rtol=0, atol=1e-14)
        t = escape.transition("ball", BALL, **arguments)
        self.assertEqual(t["points"].shape, (64, 2))
        self.assertEqual(len(cli_transition(0.01)["trace"]["points"]), 64)


class Misuse(unittest.TestCase):
    """Every misuse gets the documented exception, naming the argument."""

    def assert_raises_naming(self, exception, words, call, *args, **kwargs):
        with self.assertRaises(exception) as raised:
            call(*args, **kwargs)
        for word in words:
            self.assertIn(word, str(raised.exception))
        return raised.exception

    def test_wrong_types_are_type_errors_naming_the_argument(self):
        section = dict(section="dx=-0.02")
        T = TypeError
        self.assert_raises_naming(T, ["energy", "bool"], escape.transition, "ball", BALL,
                                  energy=True, **section)
        self.assert_raises_naming(T, ["energy", "str"], escape.transition, "ball", BALL,
                                  energy="0.01", **section)
        self.assert_raises_naming(T, ["energy", "required"], escape.transition, "ball", BALL,
                                  **section)
        self.assert_raises_naming(T, ["section", "required"], escape.transition, "ball", BALL,
                                  energy=0.01)
        self.assert_raises_naming(T, ["points", "int", "float"], escape.transition, "ball",
                                  BALL, energy=0.01, points=64.0, **section)
        self.assert_raises_naming(T, ["points", "bool"], escape.transition, "ball", BALL,
                                  energy=0.01, points=True, **section)
        self.assert_raises_naming(T, ["rays", "NoneType"], escape.boundary, "ball", BALL,
                                  energy=0.01, rays=None, **section)
        self.assert_raises_naming(T, ["threads", "float"], escape.boundary, "ball", BALL,
                                  energy=0.01, threads=1.5, **section)
        self.assert_raises_naming(T, ["model", "NoneType"], escape.linearize, None)
        self.assert_raises_naming(T, ["parameters", "dict", "str"], escape.linearize, "ball",
                                  "c_d=0.5")
        self.assert_raises_naming(T, ["parameters['c_d']", "bool"], escape.equilibria, "ball",
                                  {"c_d": True})
        self.assert_raises_naming(T, ["parameters['c_d']", "NoneType"], escape.linearize,
                                  "ball", {"c_d": None})
        self.assert_raises_naming(T, ["rays_per_ray"], escape.boundary, "ball", BALL,
                                  energy=0.01, rays_per_ray=3, **section)
        self.assert_raises_naming(T, ["set", "dict", "c_d=0.5"], escape.command, "transition",
                                  model="ball", set="c_d=0.5", energy=0.01, **section)
        self.assert_raises_naming(T, ["energy", "list"], escape.command, "transition",
                                  model="ball", energy=[0.01], **section)
        self.assert_raises_naming(T, ["energy_range", "float"], escape.lyapunov, "pcr3bp", {},
                                  "L1", 1e-4)
        self.assert_raises_naming(T, ["energy_range[1]", "str"], escape.lyapunov, "pcr3bp", {},
                                  "L1", (1e-4, "1e-3"))
        self.assert_raises_naming(T, ["to", "str"], escape.continue_equilibrium, "pcr3bp", {},
                                  "L1", "c_h", "0.2")
        self.assert_raises_naming(T, ["path"], escape.load_plugin, None)
        self.assert_raises_naming(T, ["name", "int"], escape.command, 3)

    def test_bad_values_are_value_errors_naming_the_argument(self):
        section = dict(section="dx=-0.02")
        V = ValueError
        for n in (2, 0, -1):
            self.assert_raises_naming(V, ["rays must be >= 3", f"got {n}"], escape.boundary,
                                      "ball", BALL, energy=0.01, rays=n, **section)
        self.assert_raises_naming(V, ["rays", "out of range"], escape.boundary, "ball", BALL,
                                  energy=0.01, rays=10**12, **section)
        for method in ("linear", "bisection"):
            self.assert_raises_naming(V, ["rays must be <= 1000000", "got 1000000000"],
                                      escape.boundary, "ball", BALL, method=method,
                                      energy=0.01, rays=10**9, **section)
        self.assert_raises_naming(V, ["threads must be >= 0"], escape.boundary,
                                  "ball", BALL, energy=0.01, threads=-1, **section)
        for tol in (-1, 0, 1, 1e-300):
            self.assert_raises_naming(V, ["tol %g is not a usable boundary tolerance" % tol,
                                          "[1e-14, 0.01)"], escape.boundary, "ball", BALL,
                                      energy=0.01, tol=tol, **section)
        self.assert_raises_naming(V, ["tol", "linear"], escape.boundary, "ball", BALL,
                                  method="linear", energy=0.01, tol=1e-8, **section)
        self.assert_raises_naming(V, ["energy must be a finite number > 0", "got -1"],
                                  escape.boundary, "ball", BALL, energy=-1, **section)
        self.assert_raises_naming(V, ["boundary method", "nope"], escape.boundary, "ball", BALL,
                                  method="nope", energy=0.01, **section)
        for energy_range in ((1e-4,), (1e-4, 2e-4, 3e-4), ()):
            self.assert_raises_naming(V, ["energy_range must be a pair", str(len(energy_range))],
                                      escape.lyapunov, "pcr3bp", {}, "L1", energy_range)

    def test_a_failed_computation_is_a_runtime_error_in_both_front_ends(self):
        arguments = dict(energy=0.01, section="dx=-0.02")
        not_a_saddle = {"omega": 10}
        with self.assertRaises(RuntimeError) as native:
            escape.boundary("ball", not_a_saddle, method="linear", **arguments)
        with self.assertRaises(RuntimeError) as tool:
            escape.command("boundary", model="ball", set=not_a_saddle, method="linear",
                           **arguments)
        self.assertNotIsInstance(tool.exception, escape.Incomplete)
        self.assertEqual(str(native.exception), str(tool.exception))

    def test_a_boundary_with_failed_rays_is_incomplete_in_both_front_ends(self):
        # Most meridians of this nonlinear ellipsoid do not reach the section.
        model, parameters = "pcr3bp", {"drag": "internal", "c_h": 0.01}
        arguments = dict(energy=1e-4, section="dx=-0.01", rays=16)
        with self.assertRaises(escape.Incomplete) as tool:
            escape.command("boundary", model=model, set=parameters, method="ellipsoid",
                           energy_mode="quadratic", no_worst_case=True, quiet=True, **arguments)
        failed = tool.exception.result["failed_rays"]
        self.assertGreater(len(failed), 1)
        self.assertEqual(len({tuple(ray["direction"]) for ray in failed}), len(failed))
        self.assertIn("INCOMPLETE boundary", str(tool.exception))
        # The native function: the same, with the points found in .result.
        with self.assertRaises(escape.Incomplete) as native:
            escape.boundary(model, parameters, energy=1e-4, section="dx=-0.02",
                            method="ellipsoid", rays=16)
        self.assertIn("INCOMPLETE boundary", str(native.exception))
        result = native.exception.result
        self.assertGreater(result["summary"]["rays_failed"], 0)
        self.assertEqual(len(result["points"]) + result["summary"]["rays_failed"], 16)
        self.assertEqual(len(result["failed_rays"]), result["summary"]["rays_failed"])

    def test_a_section_through_a_primary_is_warned_about_by_name(self):
        for call in (lambda: escape.transition("pcr3bp", {}, energy=1e-3, section="x=0.999046"),
                     lambda: escape.boundary("pcr3bp", {}, energy=1e-3, section="x=0.999046",
                                             method="linear")):
            with self.assertWarnsRegex(RuntimeWarning, "passes .* from the primary m2"):
                call()

    def test_usage_errors_are_value_errors_of_their_own(self):
        for options in (dict(no_such_option=1), dict(rays=True), dict()):
            with self.subTest(**options):
                with self.assertRaises(escape.UsageError):
                    escape.command("boundary", model="ball", energy=0.01, section="dx=-0.02",
                                   method="linear" if options else None, **options)
        with self.assertRaises(escape.UsageError) as raised:
            escape.command("no_such_command")
        self.assertIn("transition", str(raised.exception))  # lists the commands
        self.assertTrue(issubclass(escape.UsageError, ValueError))

    def test_text_outputs_are_returned_as_text(self):
        catalogue = escape.command("models")
        self.assertIsInstance(catalogue, dict)
        self.assertEqual([m["name"] for m in catalogue["models"]],
                         [m["name"] for m in escape.models()])
        text = escape.command("models", json=False)
        self.assertIsInstance(text, str)
        self.assertIn("ball", text)
        csv = cli_transition(0.01, csv=True, points=5)
        self.assertIsInstance(csv, str)
        self.assertEqual(csv.splitlines()[0], "dy,dpy")
        self.assertEqual(len(csv.splitlines()), 6)
        for name in ("boundary", "transition", "continue", "models"):
            help_text = escape.command(name, help=True)
            self.assertIsInstance(help_text, str)
            self.assertIn(f"usage: escape {name}", help_text)
        branch = escape.command("continue", model="pcr3bp", set={"drag": "external"},
                                **{"from": "L1"}, param="c_h", to=0.01, json=False)
        self.assertIsInstance(branch, str)


class CtrlC(unittest.TestCase):
    """SIGINT 0.5 s into a long call raises KeyboardInterrupt promptly; the next call works."""

    def interrupt_after(self, seconds):
        timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
        timer.start()
        return timer

    def assert_interrupted_promptly(self, call):
        start = time.monotonic()
        timer = self.interrupt_after(0.5)
        try:
            with self.assertRaises(KeyboardInterrupt):
                call()
        finally:
            timer.cancel()
        elapsed = time.monotonic() - start
        self.assertLess(elapsed, 2.5, f"KeyboardInterrupt {elapsed - 0.5:.2f} s after SIGINT")
        self.assertIs(signal.getsignal(signal.SIGINT), signal.default_int_handler)

    def test_a_long_boundary_stops_on_ctrl_c(self):
        arguments = dict(energy=0.01, section="dx=-0.02", method="bisection")
        self.assert_interrupted_promptly(lambda: escape.boundary("ball", BALL, rays=20000,
                                                                 **arguments))
        after = escape.boundary("ball", BALL, rays=8, **arguments)  # the flag is cleared
        self.assertEqual(after["summary"]["stop"], "complete")
        self.assertEqual(section_points(after).shape, (8, 2))

    def test_a_long_command_stops_on_ctrl_c(self):
        arguments = dict(model="ball", set=BALL, energy=0.01, section="dx=-0.02",
                         method="bisection")
        self.assert_interrupted_promptly(
            lambda: escape.command("boundary", rays=20000, no_worst_case=True, **arguments))
        after = escape.command("boundary", rays=8, **arguments)
        self.assertEqual(after["summary"]["rays_ok"], 8)

    def test_a_handler_of_the_programs_own_is_called(self):
        calls = []

        def handler(number, frame):
            calls.append(number)
            raise TimeoutError("stopped by the program's handler")

        previous = signal.signal(signal.SIGINT, handler)
        try:
            start = time.monotonic()
            timer = self.interrupt_after(0.5)
            with self.assertRaises(TimeoutError):
                escape.boundary("ball", BALL, energy=0.01, section="dx=-0.02", rays=20000)
            timer.cancel()
            self.assertLess(time.monotonic() - start, 2.5)
            self.assertEqual(calls, [signal.SIGINT])
            self.assertIs(signal.getsignal(signal.SIGINT), handler)
        finally:
            signal.signal(signal.SIGINT, previous)


class Threads(unittest.TestCase):
    def test_boundaries_run_side_by_side_with_the_gil_released(self):
        arguments = dict(energy=0.01, section="dx=-0.02", method="bisection", rays=32, threads=1)
        alone = escape.boundary("ball", BALL, **arguments)
        results = [None, None]

        def work(k):
            results[k] = escape.boundary("ball", BALL, **arguments)

        threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for r in results:
            np.testing.assert_array_equal(section_points(r), section_points(alone))


class WorkedExample(unittest.TestCase):
    def test_the_example_redraws_the_study_with_its_numbers(self):
        answers = json.loads(
            (SOURCE / "tests/package/answers/pcr3bp_drag_equilibria.json").read_text())
        fold = next(a for a in answers["answers"] if a["key"] == "L2 fold c_h")
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([sys.executable, str(SOURCE / "examples/python/pcr3bp_drag_equilibria.py"),
                            out], check=True, env=os.environ)
            summary = json.loads((pathlib.Path(out) / "summary.json").read_text())
            self.assertTrue((pathlib.Path(out) / "pcr3bp_drag_equilibria_python.png").is_file())
        self.assertEqual(len(summary["L2"]["folds"]), 1)
        self.assertAlmostEqual(summary["L2"]["folds"][0], fold["expected"],
                               delta=fold["tolerance"]["absolute"])
        self.assertEqual(summary["L1"]["folds"], [])


if __name__ == "__main__":
    unittest.main()
