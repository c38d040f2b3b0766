"""Prints a pytest JUnit XML report's counts on one line: scripts/junit_counts.py REPORT.xml"""

import sys
import xml.etree.ElementTree as ET

try:
    root = ET.parse(sys.argv[1]).getroot()
except (OSError, ET.ParseError):
    print("no report (pytest did not finish)")
    sys.exit()
suite = root if root.tag == "testsuite" else root.find("testsuite")
n, f, e, k = (int(suite.get(a, 0)) for a in ("tests", "failures", "errors", "skipped"))
print(f"{n - f - e - k} passed, {f} failed, {e} errors, {k} skipped ({float(suite.get('time', 0)):.0f} s)")
