#!/usr/bin/python3
"""Checks a junit.xml as a CI reporter reads it, and prints what it found.

    check_junit.py FILE

A <testsuites> root with one <testsuite>; the suite's tests / failures / errors / skipped counts
equal its <testcase> children; every testcase has a name and a classname; a <failure> or <error>
has a message. Prints "tests=N failures=F errors=E skipped=S" and one line per failed, errored or
skipped case ("failure: NAME: MESSAGE"). Exit 0 if the file is well formed, 1 otherwise.
"""

import sys
import xml.etree.ElementTree as ET


def main(path):
    root = ET.parse(path).getroot()
    if root.tag != "testsuites":
        raise ValueError(f"root is <{root.tag}>, not <testsuites>")
    suites = root.findall("testsuite")
    if len(suites) != 1:
        raise ValueError(f"{len(suites)} testsuites, expected 1 per run")
    suite = suites[0]
    cases = suite.findall("testcase")
    counts = {"tests": len(cases), "failures": 0, "errors": 0, "skipped": 0}
    lines = []
    for case in cases:
        for attr in ("name", "classname"):
            if not case.get(attr):
                raise ValueError(f"a testcase without {attr}")
        for tag, key in (("failure", "failures"), ("error", "errors"), ("skipped", "skipped")):
            for el in case.findall(tag):
                counts[key] += 1
                message = el.get("message")
                if tag != "skipped" and not message:
                    raise ValueError(f"<{tag}> of {case.get('name')} has no message")
                lines.append(f"{tag}: {case.get('name')}: {message}")
    for key, n in counts.items():
        for el in (suite, root):
            if int(el.get(key, "-1")) != n:
                raise ValueError(f"<{el.tag}> says {key}={el.get(key)}, the cases say {n}")
    print(" ".join(f"{k}={v}" for k, v in counts.items()))
    for line in lines:
        print(line)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1]))
    except (ValueError, ET.ParseError, OSError, IndexError) as e:
        print(f"check_junit.py: {e}", file=sys.stderr)
        sys.exit(1)
