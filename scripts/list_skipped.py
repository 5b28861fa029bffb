#!/usr/bin/env python3
"""list_skipped: every gtest case that ran as skipped (GTEST_SKIP), with its reason.

  scripts/list_skipped.py <gtest XML directory>

CTest counts a gtest binary whose cases skipped as passed; scripts/test.sh runs this after CTest
so that a skipped check (CUDA without a GPU, a tmpfs where mount is refused, ...) is said, not
hidden. Reads the XML files gtest writes (catkin: build/<pkg>/test_results/<pkg>/gtest-*.xml).
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def skipped_cases(directory):
    out = []
    for path in sorted(glob.glob(os.path.join(directory, "gtest-*.xml"))):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as e:
            out.append((os.path.basename(path), "(unreadable: %s)" % e))
            continue
        for case in root.iter("testcase"):
            if case.get("result") != "skipped":
                continue
            reason = ""
            element = case.find("skipped")
            if element is not None:
                # gtest's message is "<file>:<line>\n<the GTEST_SKIP text>" (gtest 1.12, Debian
                # 12) or the same with a newline after it (1.15, Debian 13): the text alone.
                lines = (element.get("message") or "").strip().split("\n")
                reason = lines[-1].strip() if len(lines) > 1 else ""
            out.append(("%s.%s" % (case.get("classname"), case.get("name")), reason))
    return out


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    cases = skipped_cases(sys.argv[1])
    if not cases:
        print("skipped tests: none")
    else:
        print("skipped tests: %d" % len(cases))
        for name, reason in cases:
            print("  SKIPPED %s: %s" % (name, reason or "(no reason given)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
