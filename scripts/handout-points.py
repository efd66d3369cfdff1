#!/usr/bin/env python3
"""Writes the points tables of the handouts from the rubric (grader/rubric.json).

Each assignments/a*/HANDOUT.md holds its table between two marker lines,

  <!-- points: BEGIN ... -->
  <!-- points: END -->

and this script rewrites what lies between them: one row per task tag (A1T1, A1G1, A2T3,
A3G2, ...) with the tests of that tag and their points, which is exactly what
`cg-grade --only <tag>` grades, and for the image tests without a task tag (A3.<scene>.gl
and .software) one row per scene. Everything else in a handout is left as it is.

  scripts/handout-points.py            rewrite the tables
  scripts/handout-points.py --check    exit 1, naming each stale handout, when one is out
                                       of date (tests/test_handouts.cpp runs this)
"""
import argparse
import json
import os
import re
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HANDOUTS = {
    "A1": "assignments/a1_vectors/HANDOUT.md",
    "A2": "assignments/a2_brdf/HANDOUT.md",
    "A3": "assignments/a3_shading/HANDOUT.md",
    "A4": "assignments/a4_measured/HANDOUT.md",
}
BEGIN = ("<!-- points: BEGIN. Generated from grader/rubric.json by scripts/handout-points.py:"
         " change the rubric, then run the script; do not edit by hand. -->")
END = "<!-- points: END -->"
TAG = re.compile(r"^A\d+[TG]\d+$")

# What a visibility means to a student, as a mark after the test's points.
MARKS = {
    "after_due_date": ("†", "on Gradescope its result shows after the due date (your own "
                       "`cg-grade` shows it now); the points count either way"),
    "after_published": ("‡", "on Gradescope its result shows once the grades are published; "
                        "the points count either way"),
    "hidden": ("§", "a hidden test: not in your copy of the grader; graded when you "
               "submit, and you see only its name, score and status"),
}


def points(x):
    return f"{x:g}"


def tag_of(test_id):
    first = test_id.split(".")[0]
    return first if TAG.match(first) else None


def label(test):
    """A test's short name within its task: "random", "GLSL extreme", "image (GL)"."""
    if test.get("kind") == "image":
        return f"image `{os.path.basename(test.get('scene', '?'))}` ({path_name(test)})"
    words = test["id"].split(".")[-1]
    if test.get("kind") == "fit":  # A4T2.fit.cook_torrance: the solver run with your residual
        return f"fit of {words.replace('_', '-')}"
    if test.get("language") == "glsl":  # its row says "in GLSL" already: A1G1.reflection.glsl_extreme
        words = re.sub(r"^glsl_?", "", words) or "random"
    return words.replace("_", " ")


def path_name(test):
    return {"gl": "GL", "software": "software"}.get(test.get("path", ""), test.get("path", "?"))


def scored(test, default_visibility, used):
    """ "random 3", with the mark of its visibility."""
    vis = test.get("visibility", default_visibility)
    mark = MARKS.get(vis, ("", ""))[0]
    if mark:
        used.add(vis)
    if test["points"] == 0:
        return f"0{mark} (reported, not scored)"
    return f"{points(test['points'])}{mark}"


def subject(tests):
    """The function(s) a tag's tests check, in the handout's words."""
    names = []
    for t in tests:
        name = t.get("function")
        if name and name not in names:
            names.append(name)
    glsl = any(t.get("language") == "glsl" or t.get("path") == "gl" for t in tests) and all(
        t.get("language") == "glsl" or t.get("kind") == "image" for t in tests)
    text = ", ".join(f"`{n}`" for n in names) or "—"
    return text + (" in GLSL" if glsl and names else "")


def scene_key(test_id):
    # "A3.bunny.gl" -> "A3.bunny"
    return ".".join(test_id.split(".")[:2])


def scene_shows(test):
    """What a scene shows: its rubric name less the assignment and the path in brackets."""
    m = re.match(r"^A\d+\s+(.*?)\s*\([^()]*\)\s*$", test.get("name", ""))
    return m.group(1) if m else test.get("name", test["id"])


def render(rubric, assignment):
    default = rubric.get("defaults", {}).get("visibility", "visible")
    mine = [t for t in rubric["tests"] if re.match(rf"^{assignment}(?!\d)", t["id"])]
    if not mine:
        raise SystemExit(f"handout-points.py: grader/rubric.json has no test of {assignment}")
    used = set()
    lines = [BEGIN, ""]

    tagged, scenes = {}, {}
    for t in mine:
        tag = tag_of(t["id"])
        if tag:
            tagged.setdefault(tag, []).append(t)
        else:
            scenes.setdefault(scene_key(t["id"]), []).append(t)

    total = sum(t["points"] for t in mine)
    if tagged:
        lines += ["| tag | checks | tests and their points | points |", "|---|---|---|---|"]
        for tag in sorted(tagged, key=task_order):
            tests = tagged[tag]
            several = len({t.get("function") for t in tests if t.get("function")}) > 1
            parts = ", ".join(f"{t['function'] + ' ' if several and t.get('function') else ''}{label(t)} "
                              f"{scored(t, default, used)}" for t in tests)
            lines.append(f"| {tag} | {subject(tests)} | {parts} | {points(sum(t['points'] for t in tests))} |")
        lines.append("")
    if scenes:
        # Each scene is rendered on both paths: GL with the shaders, software with the C++.
        paths = []
        for tests in scenes.values():
            for t in tests:
                if t.get("path") not in paths:
                    paths.append(t.get("path"))
        lines += ["| image test | scene | shows | " + " | ".join(f"{path_name({'path': p})} path: points (renders with)" for p in paths) + " |",
                  "|---|---|---|" + "---|" * len(paths)]
        for key, tests in scenes.items():
            cells = []
            for p in paths:
                these = [t for t in tests if t.get("path") == p]
                cells.append("; ".join(f"{scored(t, default, used)} ({', '.join(sorted(t.get('tasks', []), key=task_order))})"
                                       for t in these) or "—")
            scene = os.path.basename(tests[0].get("scene", "?"))
            lines.append(f"| `{key}` | `{scene}` | {scene_shows(tests[0])} | " + " | ".join(cells) + " |")
        lines.append("")

    summary = f"{assignment}: {points(total)} points in all"
    if tagged and scenes:
        summary += (f", {points(sum(t['points'] for ts in tagged.values() for t in ts))} in the tagged tasks"
                    f" and {points(sum(t['points'] for ts in scenes.values() for t in ts))} in the image tests")
    lines.append(summary + ".")
    for vis in ("after_due_date", "after_published", "hidden"):
        if vis in used:
            mark, text = MARKS[vis]
            lines += ["", f"{mark} {text}."]
    lines += ["", END]
    return "\n".join(lines)


def task_order(task):
    """A1T2 before A1T10, and the C++ tasks before their GLSL twins."""
    m = re.match(r"^A(\d+)([TG])(\d+)$", task)
    return (int(m.group(1)), m.group(2) == "G", int(m.group(3))) if m else (1 << 30, False, 0)


def rewrite(text, table, path):
    begin = text.find("<!-- points: BEGIN")
    end = text.find(END)
    if begin < 0 or end < begin:
        raise SystemExit(f"handout-points.py: {path} has no '<!-- points: BEGIN' ... '{END}' markers; "
                         "put them where its points table goes")
    return text[:begin] + table + text[end + len(END):]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="exit 1 when a handout's table is out of date")
    parser.add_argument("--rubric", default=os.path.join(REPO, "grader", "rubric.json"))
    args = parser.parse_args()
    with open(args.rubric, encoding="utf-8") as f:
        rubric = json.load(f)

    stale = []
    for assignment, rel in HANDOUTS.items():
        path = os.path.join(REPO, rel)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        new = rewrite(text, render(rubric, assignment), rel)
        if new == text:
            continue
        if args.check:
            stale.append(rel)
        else:
            with open(path, "w", encoding="utf-8") as f:
                f.write(new)
            print(f"rewrote the points table of {rel}")
    if stale:
        for rel in stale:
            print(f"{rel}: its points table does not match grader/rubric.json", file=sys.stderr)
        print("Run scripts/handout-points.py to regenerate the tables, then commit the handouts.", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
