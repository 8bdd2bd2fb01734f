#!/usr/bin/python3
"""Self-test of check_study_answers.py on a tiny fake study: right answers pass, a wrong
number or an answer pointing at nothing fails with a message naming the study, the key, the
expected and actual values and the tolerance, and --update rewrites only the expected values.
"""

import json
import pathlib
import subprocess
import sys
import tempfile
import unittest

CHECKER = pathlib.Path(__file__).with_name("check_study_answers.py")

META = {
    "study": "fake",
    "files": ["table.csv"],
    "parameters": {"k1": -5.91, "mode": "full"},
    "branches": [{"name": "L1", "steps": 23}, {"name": "L2", "steps": 171, "fold": 0.1756}],
}
TABLE = "curve,x,y\n0,1.0,10.0\n0,2.0,20.0\n1,3.0,-30.0\n1,4.0,40.0\n"


def answer(key, expected, **location):
    entry = {"key": key, **location, "expected": expected}
    if isinstance(expected, (int, float)) and not isinstance(expected, bool):
        entry["tolerance"] = {"relative": 1e-9}
    entry["reason"] = "test"
    return entry


GOOD = [
    answer("k1", -5.91, meta=["parameters", "k1"]),
    answer("mode", "full", meta=["parameters", "mode"]),
    answer("L2 steps", 171, meta=["branches", {"name": "L2"}, "steps"]),
    answer("first branch steps", 23, meta=["branches", 0, "steps"]),
    answer("rows", 4, csv="table.csv", select="count"),
    answer("curve 1 rows", 2, csv="table.csv", where={"curve": 1}, select="count"),
    answer("y min of curve 1", -30.0, csv="table.csv", column="y", where={"curve": 1},
           select="min"),
    answer("x max", 4.0, csv="table.csv", column="x", select="max"),
    answer("last y", 40.0, csv="table.csv", column="y", select=-1),
    answer("second x", 2.0, csv="table.csv", column="x", select=1),
    {"key": "x bound", "csv": "table.csv", "column": "x", "select": "max", "at_most": 4.0,
     "reason": "test"},
]


class CheckStudyAnswers(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = pathlib.Path(self.tmp.name)
        self.out = self.dir / "out"
        self.out.mkdir()
        (self.out / "meta.json").write_text(json.dumps(META))
        (self.out / "table.csv").write_text(TABLE)
        self.answers = self.dir / "fake.json"

    def tearDown(self):
        self.tmp.cleanup()

    def run_checker(self, answers, *flags, study="fake"):
        self.answers.write_text(json.dumps({"study": study, "answers": answers}))
        r = subprocess.run([sys.executable, str(CHECKER), *flags, str(self.answers),
                            str(self.out)], capture_output=True, text=True)
        return r.returncode, r.stdout + r.stderr

    def assert_fails(self, entry, *needles):
        code, output = self.run_checker(GOOD + [entry])
        self.assertEqual(code, 1, output)
        for needle in ("FAIL fake: " + entry["key"],) + needles:
            self.assertIn(needle, output)
        return output

    def test_right_answers_pass(self):
        code, output = self.run_checker(GOOD)
        self.assertEqual(code, 0, output)
        self.assertIn(f"all {len(GOOD)} answer(s) match", output)

    def test_wrong_number_names_study_key_values_and_tolerance(self):
        self.assert_fails(answer("k1", -5.9, meta=["parameters", "k1"]),
                          "expected -5.9", "got -5.91", "relative 1e-09")

    def test_wrong_csv_number_fails(self):
        self.assert_fails(answer("y min", -29.0, csv="table.csv", column="y", select="min"),
                          "expected -29.0", "got -30.0")

    def test_tolerance_is_relative_to_the_expected_value(self):
        inside = answer("x max", 4.0 * (1 + 0.9e-9), csv="table.csv", column="x", select="max")
        self.assertEqual(self.run_checker([inside])[0], 0)
        outside = answer("x max", 4.0 * (1 + 1.1e-9), csv="table.csv", column="x", select="max")
        self.assertEqual(self.run_checker([outside])[0], 1)
        absolute = dict(outside, tolerance={"absolute": 1e-8})
        self.assertEqual(self.run_checker([absolute])[0], 0)

    def test_wrong_count_and_string_fail(self):
        self.assert_fails(answer("rows", 5, csv="table.csv", select="count"), "got 4")
        self.assert_fails(answer("mode", "quadratic", meta=["parameters", "mode"]),
                          'got "full"', "exact")

    def test_bound_above_the_value_fails(self):
        self.assert_fails({"key": "y bound", "csv": "table.csv", "column": "y", "select": "max",
                           "at_most": 39.0}, "expected at most 39.0", "got 40.0")

    def test_missing_meta_key_fails(self):
        self.assert_fails(answer("k3", 1.0, meta=["parameters", "k3"]),
                          "meta.json has no 'k3' at parameters")
        self.assert_fails(answer("L3", 1.0, meta=["branches", {"name": "L3"}, "steps"]),
                          'has 0 elements matching {"name": "L3"}')
        self.assert_fails(answer("branch 5", 1.0, meta=["branches", 5, "steps"]),
                          "no element 5 at branches")

    def test_missing_csv_file_column_or_rows_fail(self):
        self.assert_fails(answer("z", 1.0, csv="other.csv", column="z", select=0),
                          "other.csv does not exist")
        self.assert_fails(answer("z", 1.0, csv="table.csv", column="z", select=0),
                          "table.csv has no column 'z'")
        self.assert_fails(answer("curve 7", 1.0, csv="table.csv", column="x",
                                 where={"curve": 7}, select="min"),
                          'has no rows where {"curve": 7}')
        self.assert_fails(answer("row 9", 1.0, csv="table.csv", column="x", select=9),
                          "has 4 rows, no row 9")

    def test_entry_without_location_or_expected_value_fails(self):
        self.assert_fails({"key": "nowhere", "expected": 1.0}, "names neither")
        self.assert_fails({"key": "no value", "meta": ["parameters", "k1"]},
                          "has no expected value")

    def test_other_study_or_missing_files_fail(self):
        code, output = self.run_checker(GOOD, study="other")
        self.assertEqual(code, 1, output)
        self.assertIn('names the study "fake"', output)
        (self.out / "meta.json").unlink()
        code, output = self.run_checker(GOOD)
        self.assertEqual(code, 1, output)
        self.assertIn("meta.json does not exist", output)
        code, output = self.run_checker([])
        self.assertEqual(code, 1, output)
        missing = subprocess.run([sys.executable, str(CHECKER), str(self.dir / "none.json"),
                                  str(self.out)], capture_output=True, text=True)
        self.assertEqual(missing.returncode, 1)
        self.assertIn("none.json does not exist", missing.stdout)

    def test_update_rewrites_only_the_expected_values(self):
        stale = [dict(e, expected=0.5) if e["key"] == "k1" else e for e in GOOD]
        self.assertEqual(self.run_checker(stale)[0], 1)
        self.answers.write_text(json.dumps({"study": "fake", "answers": stale}))
        r = subprocess.run([sys.executable, str(CHECKER), "--update", str(self.answers),
                            str(self.out)], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertIn("update fake: k1: 0.5 -> -5.91", r.stdout)
        rewritten = json.loads(self.answers.read_text())
        self.assertEqual(rewritten["answers"], GOOD)
        check = subprocess.run([sys.executable, str(CHECKER), str(self.answers), str(self.out)],
                               capture_output=True, text=True)
        self.assertEqual(check.returncode, 0, check.stdout)

    def test_update_refuses_answers_pointing_at_nothing(self):
        entries = GOOD + [answer("k3", 1.0, meta=["parameters", "k3"])]
        code, output = self.run_checker(entries, "--update")
        self.assertEqual(code, 1, output)
        self.assertIn("file not rewritten", output)
        self.assertEqual(json.loads(self.answers.read_text())["answers"], entries)


if __name__ == "__main__":
    unittest.main(verbosity=2)
