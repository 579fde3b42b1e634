#!/usr/bin/env python3
"""Sums the JUnit XML results of the three suites, prints each suite's count,
the failing tests with their messages, and one closing line
"N passed, M failed[, K skipped]". Exit status 1 when anything failed or a
requested suite ran no test.

File names tell the suites apart: gtest-*.xml (catkin gtest), pytest.xml,
rosunit-*.xml (the test cases a rostest test node ran) and rostest-*.xml
(rostest's own wrapper: only its failures count, they mean the launch or a
test node itself broke; and a wrapper whose test node wrote no case counts
as failed, since rostest itself calls that a success)."""

import argparse
import glob
import os
import sys
import xml.etree.ElementTree as ET


def suite_of(path):
    name = os.path.basename(path)
    # catkin writes MISSING-<name>.xml (one failure) when a test binary died
    # before writing its results, e.g. on a segfault: it counts in its suite.
    if name.startswith("MISSING-"):
        name = name[len("MISSING-"):]
    if name.startswith("gtest-"):
        return "gtest"
    if name.startswith("rosunit-"):
        return "rostest"
    if name.startswith("rostest-"):
        return "rostest-wrapper"
    if name.startswith("pytest"):
        return "pytest"
    return None


def cases(path):
    """(name, outcome, message) for every test case in a JUnit file; a file
    that is not valid XML counts as one failure."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        return [(os.path.basename(path), "failed", "unreadable result file: %s" % e)]
    out = []
    suites = [root] if root.tag == "testsuite" else root.iter("testsuite")
    for suite in suites:
        found = list(suite.iter("testcase"))
        for case in found:
            name = "%s.%s" % (case.get("classname", ""), case.get("name", ""))
            bad = case.find("failure") if case.find("failure") is not None else case.find("error")
            if bad is not None:
                out.append((name, "failed", (bad.get("message") or bad.text or "").strip()))
            elif case.find("skipped") is not None or case.get("result") == "skipped":
                skipped = case.find("skipped")
                out.append((name, "skipped", (skipped.get("message", "") if skipped is not None else "")))
            else:
                out.append((name, "passed", ""))
        # A suite-level error without test cases (a test node that died before running).
        errors = int(suite.get("errors", 0) or 0) + int(suite.get("failures", 0) or 0)
        if errors and not any(o == "failed" for _, o, _ in out):
            out.append((suite.get("name", os.path.basename(path)), "failed",
                        "%d error(s) reported by the suite itself (see the suite's log)" % errors))
    return out


def test_name(wrapper_case):
    """The launch file's test-name of a rostest wrapper case
    ("rostest.runner.RosTest.test<test-name>")."""
    name = wrapper_case.split(".")[-1]
    return name[len("test"):] if name.startswith("test") else name


def ran_cases(folder, wrapper_case):
    """Did the test node of a rostest wrapper case write at least one test
    case (rosunit-<test-name>.xml)?"""
    path = os.path.join(folder, "rosunit-%s.xml" % test_name(wrapper_case))
    return os.path.isfile(path) and bool(cases(path))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--suites", nargs="+", required=True)
    parser.add_argument("dirs", nargs="+")
    args = parser.parse_args()

    totals = {s: {"passed": 0, "failed": 0, "skipped": 0} for s in args.suites}
    failures = []
    for d in args.dirs:
        for path in sorted(glob.glob(os.path.join(d, "*.xml"))):
            suite = suite_of(path)
            if suite == "rostest-wrapper":
                if "rostest" in totals:
                    for name, outcome, msg in cases(path):
                        if outcome == "failed":
                            totals["rostest"]["failed"] += 1
                            failures.append(("rostest", os.path.basename(path) + ": " + name, msg))
                        elif not ran_cases(d, name):
                            # rostest says SUCCESS when its test node never ran a case, e.g.
                            # when a node of the launch took its name and was shut down.
                            totals["rostest"]["failed"] += 1
                            failures.append(("rostest", os.path.basename(path) + ": " + name,
                                             "its test node wrote no test case (rosunit-%s.xml missing or "
                                             "empty): it did not run" % test_name(name)))
                continue
            if suite not in totals:
                continue
            for name, outcome, msg in cases(path):
                totals[suite][outcome] += 1
                if outcome == "failed":
                    failures.append((suite, name, msg))

    ok = True
    for suite in args.suites:
        t = totals[suite]
        ran = t["passed"] + t["failed"]
        line = "[test] %-8s %d passed, %d failed" % (suite, t["passed"], t["failed"])
        if t["skipped"]:
            line += ", %d skipped" % t["skipped"]
        if ran == 0:
            line += "  <- this suite ran no test"
            ok = False
        print(line)
    for suite, name, msg in failures:
        print("[test] FAILED (%s) %s\n    %s" % (suite, name, msg.replace("\n", "\n    ")[:2000]))
    passed = sum(t["passed"] for t in totals.values())
    failed = sum(t["failed"] for t in totals.values())
    skipped = sum(t["skipped"] for t in totals.values())
    closing = "%d passed, %d failed" % (passed, failed)
    if skipped:
        closing += ", %d skipped" % skipped
    print(closing)
    return 0 if ok and failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
