"""The Python module escape: the catalogue, the computations against the command-line tool,
the errors, the GIL, and the worked example against the study it redraws.

    PYTHONPATH=<build>/python ESCAPE_SOURCE_DIR=<source> python3 -m unittest test_escape_module
"""

import json
import os
import pathlib
import subprocess
import sys
import tempfile
import threading
import unittest

import numpy as np

import escape

SOURCE = pathlib.Path(os.environ.get("ESCAPE_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
BALL = {"omega": 1, "c_d": 0.5}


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

    def test_transition_trace_is_the_tools_in_two_and_three_dof(self):
        for model, parameters, equilibrium, section, energy in (
                ("ball", BALL, "saddle", "dx=-0.02", 0.01),
                ("cr3bp", {"preset": "sun-jupiter", "drag": "internal", "c_h": 1e-3}, "L1",
                 "dx=-0.01", 1e-4)):
            py = escape.transition(model, parameters, equilibrium, energy=energy,
                                   section=section, points=32)
            cli = escape.command("transition", model=model, set=parameters,
                                 equilibrium=equilibrium, energy=energy, section=section)
            np.testing.assert_allclose(py["semi_axes"], cli["trace"]["semi_axes"], rtol=1e-14)
            self.assertAlmostEqual(py["volume"], cli["trace"]["volume"], delta=1e-14 * py["volume"])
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
        self.assertTrue(py["closed"])
        self.assertEqual(py["points"].shape, (16, 2))
        np.testing.assert_allclose(py["points"], cli["points"], rtol=0, atol=1e-14)

    def test_continuation_through_the_command(self):
        branch = escape.continue_equilibrium("pcr3bp", {"drag": "external"}, "L1", "c_h", 0.05)
        self.assertEqual(branch["summary"]["stop_reason"], "target reached")
        self.assertAlmostEqual(branch["points"][-1]["c_h"], 0.05, delta=1e-12)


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
            escape.command("continue", model="rotating_saddle", param="c", to=1)
        self.assertIn("has 3 degrees of freedom", str(raised.exception))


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
            np.testing.assert_array_equal(r["points"], alone["points"])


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
