#!/usr/bin/env python3
"""Whether two gradings gave the same results: two results.json files (Gradescope's
format, as cg-grade writes it) compared with their timings left out (execution_time,
the "seconds" of each test's extra_data, and the seconds in the text that quotes them).
Prints each test that differs, and what; exits 1 if any does.

    bench/same_results.py BEFORE/results.json AFTER/results.json
"""
import json
import re
import sys

TIMES = re.compile(r"\d+(\.\d+)? s\b")


def stripped(path):
    with open(path) as f:
        data = json.load(f)

    def clean(value):
        if isinstance(value, dict):
            return {k: clean(v) for k, v in value.items() if k not in ("execution_time", "seconds")}
        if isinstance(value, list):
            return [clean(v) for v in value]
        if isinstance(value, str):
            return TIMES.sub("<time>", value)
        return value

    return clean(data)


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    before, after = stripped(sys.argv[1]), stripped(sys.argv[2])
    tests_before = {t.get("extra_data", {}).get("id", t.get("name")): t for t in before.get("tests", [])}
    tests_after = {t.get("extra_data", {}).get("id", t.get("name")): t for t in after.get("tests", [])}
    differ = 0
    for key in sorted(set(tests_before) | set(tests_after)):
        a, b = tests_before.get(key), tests_after.get(key)
        if a == b:
            continue
        differ += 1
        if a is None or b is None:
            print(f"{key}: only in {'the second' if a is None else 'the first'}")
            continue
        for field in sorted(set(a) | set(b)):
            if a.get(field) != b.get(field):
                print(f"{key}: {field} differs:\n  {str(a.get(field))[:400]}\n  {str(b.get(field))[:400]}")
    rest_a = {k: v for k, v in before.items() if k != "tests"}
    rest_b = {k: v for k, v in after.items() if k != "tests"}
    if rest_a != rest_b:
        differ += 1
        print("the totals or the summary differ:")
        for field in sorted(set(rest_a) | set(rest_b)):
            if rest_a.get(field) != rest_b.get(field):
                print(f"  {field}:\n  {str(rest_a.get(field))[:600]}\n  {str(rest_b.get(field))[:600]}")
    print(f"{len(tests_after)} tests: {'the same' if not differ else str(differ) + ' differ'}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
