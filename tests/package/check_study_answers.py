#!/usr/bin/python3
"""Compares a study's key numbers with its committed answer file.

    check_study_answers.py ANSWERS.json OUT_DIR            check (exit 0 ok, 1 wrong, 2 usage)
    check_study_answers.py --update ANSWERS.json OUT_DIR   rewrite the expected values

ANSWERS.json (tests/package/answers/<study>.json) names the study and lists its answers:

    {"study": "saddle_surface",
     "answers": [
       {"key": "k1", "meta": ["parameters", "k1"], "expected": -5.91,
        "tolerance": {"relative": 1e-12}, "reason": "an input, echoed"},
       {"key": "z_min", "csv": "surface.csv", "column": "z", "select": "min", ...}]}

An answer is read from OUT_DIR/meta.json along the path "meta" (object keys, array
indices, or {"field": value} for the one element of an array with that field), or from the
CSV file "csv": column "column" of the rows kept by "where" ({column: value}, optional),
reduced by "select" (a row index, negative from the end, or "min", "max", "count"; "count"
needs no column). A number passes if |actual - expected| <= max(absolute, relative *
|expected|) of its "tolerance"; a string or boolean must be equal. An answer with "at_most"
instead of "expected" is a bound the caption states (e.g. a residual below 1e-12). An answer
that points at nothing fails.

--update replaces every "expected" by the value of the run in OUT_DIR and keeps the
locations, tolerances, bounds and reasons; use it only for an intended change of results,
and review the diff before committing it.
"""

import argparse
import csv
import json
import math
import pathlib
import sys


class AnswerError(Exception):
    """An answer points at something the study did not write."""


def describe_path(path):
    return "/".join(json.dumps(p) if not isinstance(p, str) else p for p in path)


def meta_value(meta, path):
    node = meta
    for depth, step in enumerate(path):
        where = describe_path(path[:depth]) or "the top level"
        if isinstance(step, dict):
            if not isinstance(node, list):
                raise AnswerError(f"meta.json has no array at {where} to match {json.dumps(step)}")
            matches = [e for e in node if isinstance(e, dict) and
                       all(k in e and e[k] == v for k, v in step.items())]
            if len(matches) != 1:
                raise AnswerError(f"meta.json has {len(matches)} elements matching "
                                  f"{json.dumps(step)} at {where}, expected 1")
            node = matches[0]
        elif isinstance(step, int):
            if not isinstance(node, list) or not -len(node) <= step < len(node):
                raise AnswerError(f"meta.json has no element {step} at {where}")
            node = node[step]
        else:
            if not isinstance(node, dict) or step not in node:
                raise AnswerError(f"meta.json has no '{step}' at {where}")
            node = node[step]
    return node


def read_csv(path):
    if not path.is_file():
        raise AnswerError(f"{path.name} does not exist")
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise AnswerError(f"{path.name} is empty")
    return rows[0], rows[1:]


def csv_value(directory, answer, tables):
    name = answer["csv"]
    if name not in tables:
        tables[name] = read_csv(directory / name)
    header, rows = tables[name]

    def column_index(column):
        if column not in header:
            raise AnswerError(f"{name} has no column '{column}' (columns: {', '.join(header)})")
        return header.index(column)

    def number(row, i):
        try:
            return float(row[i])
        except (IndexError, ValueError):
            raise AnswerError(f"{name}: row {row} has no number in column '{header[i]}'")

    for column, value in answer.get("where", {}).items():
        i = column_index(column)
        rows = [r for r in rows if number(r, i) == value]
    where = f" where {json.dumps(answer['where'])}" if "where" in answer else ""
    select = answer.get("select")
    if select == "count":
        return len(rows)
    if "column" not in answer:
        raise AnswerError(f"names no column of {name}")
    i = column_index(answer["column"])
    values = [number(r, i) for r in rows]
    if not values:
        raise AnswerError(f"{name} has no rows{where}")
    if select == "min":
        return min(values)
    if select == "max":
        return max(values)
    if isinstance(select, int) and not isinstance(select, bool):
        if not -len(values) <= select < len(values):
            raise AnswerError(f"{name} has {len(values)} rows{where}, no row {select}")
        return values[select]
    raise AnswerError(f"unknown select {json.dumps(select)} (a row index, min, max or count)")


def actual_value(directory, meta, answer, tables):
    if "meta" in answer:
        return meta_value(meta, answer["meta"])
    if "csv" in answer:
        return csv_value(directory, answer, tables)
    raise AnswerError("names neither a meta.json path ('meta') nor a CSV file ('csv')")


def is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def compare(expected, actual, tolerance):
    """None if actual matches expected, else the reason it does not."""
    if not is_number(expected):
        return None if actual == expected and type(actual) is type(expected) else "differs"
    if not is_number(actual):
        return f"is not a number ({type(actual).__name__})"
    if not math.isfinite(actual):
        return "is not finite"
    allowed = max(tolerance.get("absolute", 0.0), tolerance.get("relative", 0.0) * abs(expected))
    difference = abs(actual - expected)
    return None if difference <= allowed else f"|difference| {difference:.3g} > {allowed:.3g}"


def format_tolerance(tolerance):
    if not tolerance:
        return "exact"
    return ", ".join(f"{k} {v:g}" for k, v in tolerance.items())


def write_answers(path, document):
    """The answer file's own layout: one line per field, so that --update diffs are small."""
    lines = ["{", f'  "study": {json.dumps(document["study"])},']
    for key, value in document.items():
        if key not in ("study", "answers"):
            lines.append(f"  {json.dumps(key)}: {json.dumps(value, ensure_ascii=False)},")
    lines.append('  "answers": [')
    entries = []
    for answer in document["answers"]:
        fields = [f"      {json.dumps(k)}: {json.dumps(v, ensure_ascii=False)}"
                  for k, v in answer.items()]
        entries.append("    {\n" + ",\n".join(fields) + "\n    }")
    lines.append(",\n".join(entries))
    lines.append("  ]")
    lines.append("}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("answers", type=pathlib.Path, help="tests/package/answers/<study>.json")
    parser.add_argument("out", type=pathlib.Path, help="the study's output directory")
    parser.add_argument("--update", action="store_true",
                        help="rewrite the expected values from OUT (an intended change only)")
    args = parser.parse_args(argv)

    if not args.answers.is_file():
        print(f"answers: {args.answers} does not exist (every study needs an answer file)")
        return 1
    try:
        document = json.loads(args.answers.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        print(f"answers: {args.answers} is not valid JSON: {e}")
        return 1
    study = document.get("study", args.answers.stem)
    meta_path = args.out / "meta.json"
    if not meta_path.is_file():
        print(f"answers: {study}: {meta_path} does not exist")
        return 1
    meta = json.loads(meta_path.read_text(encoding="utf-8"))
    if meta.get("study") != study:
        print(f"answers: {meta_path} names the study {json.dumps(meta.get('study'))}, "
              f"the answer file {json.dumps(study)}")
        return 1
    answers = document.get("answers", [])
    if not answers:
        print(f"answers: {study}: {args.answers} lists no answers")
        return 1

    tables = {}
    failures = 0
    for answer in answers:
        key = answer.get("key", "?")
        try:
            actual = actual_value(args.out, meta, answer, tables)
        except AnswerError as e:
            print(f"FAIL {study}: {key}: {e}")
            failures += 1
            continue
        if "at_most" in answer:
            bound = answer["at_most"]
            ok = is_number(actual) and math.isfinite(actual) and actual <= bound
            print(f"{'ok  ' if ok else 'FAIL'} {study}: {key}: expected at most "
                  f"{json.dumps(bound)}, got {json.dumps(actual)}")
            failures += not ok
            continue
        if args.update:
            if answer.get("expected") != actual:
                print(f"update {study}: {key}: {json.dumps(answer.get('expected'))} -> "
                      f"{json.dumps(actual)}")
            answer["expected"] = actual
            continue
        if "expected" not in answer:
            print(f"FAIL {study}: {key}: the answer has no expected value")
            failures += 1
            continue
        expected = answer["expected"]
        tolerance = answer.get("tolerance", {})
        problem = compare(expected, actual, tolerance)
        status = "ok  " if problem is None else "FAIL"
        print(f"{status} {study}: {key}: expected {json.dumps(expected)}, got {json.dumps(actual)} "
              f"(tolerance {format_tolerance(tolerance)})" +
              ("" if problem is None else f": {problem}"))
        failures += problem is not None

    if args.update:
        if failures:
            print(f"answers: {study}: {failures} answer(s) missing or outside their bounds; "
                  "file not rewritten")
            return 1
        write_answers(args.answers, document)
        print(f"answers: {study}: rewrote {args.answers}; review the diff before committing")
        return 0
    if failures:
        print(f"answers: {study}: {failures} of {len(answers)} answer(s) wrong or missing")
        return 1
    print(f"answers: {study}: all {len(answers)} answer(s) match")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
