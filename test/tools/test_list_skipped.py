#!/usr/bin/env python3
"""scripts/list_skipped.py on the XML of both gtest versions the project meets: 1.12 (Debian 12)
ends a skip's message with its text, 1.15 (Debian 13) with a newline after it; both must print
the GTEST_SKIP text, and a case that ran or failed is not listed."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "list_skipped.py")

CASES = """<?xml version="1.0" encoding="UTF-8"?>
<testsuites tests="3" name="AllTests">
  <testsuite name="CudaTest" tests="3" skipped="1">
    <testcase name="OnTheGpu" status="run" result="skipped" classname="CudaTest">
      <skipped message="/src/test/cuda_test.cpp:19&#x0A;libtorch sees no CUDA device{tail}"/>
    </testcase>
    <testcase name="Ran" status="run" result="completed" classname="CudaTest"/>
    <testcase name="Failed" status="run" result="completed" classname="CudaTest">
      <failure message="boom"/>
    </testcase>
  </testsuite>
</testsuites>
"""


def listed(xml_text):
    with tempfile.TemporaryDirectory() as directory:
        with open(os.path.join(directory, "gtest-cuda.xml"), "w") as f:
            f.write(xml_text)
        return subprocess.run([sys.executable, SCRIPT, directory], check=True,
                              capture_output=True, text=True).stdout


class ListSkipped(unittest.TestCase):
    def test_gtest_1_12_message(self):
        out = listed(CASES.format(tail=""))
        self.assertIn("skipped tests: 1", out)
        self.assertIn("SKIPPED CudaTest.OnTheGpu: libtorch sees no CUDA device", out)

    def test_gtest_1_15_message_with_a_trailing_newline(self):
        out = listed(CASES.format(tail="&#x0A;"))
        self.assertIn("SKIPPED CudaTest.OnTheGpu: libtorch sees no CUDA device", out)
        self.assertNotIn("no reason given", out)

    def test_a_skip_without_text_says_so(self):
        out = listed(CASES.replace(
            "/src/test/cuda_test.cpp:19&#x0A;libtorch sees no CUDA device{tail}",
            "/src/test/cuda_test.cpp:19&#x0A;"))
        self.assertIn("SKIPPED CudaTest.OnTheGpu: (no reason given)", out)

    def test_nothing_skipped(self):
        out = listed(CASES.format(tail="").replace('result="skipped"', 'result="completed"'))
        self.assertIn("skipped tests: none", out)


if __name__ == "__main__":
    unittest.main()
