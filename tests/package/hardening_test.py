#!/usr/bin/python3
"""The built daemon carries Debian's hardening (CMakeLists.txt, CONTOURD_HARDENING): a
position-independent executable, full RELRO with BIND_NOW, the stack protector and FORTIFY's
checked functions, as `readelf` and `nm` show them (what lintian's hardening checks read).

    hardening_test.py BUILD_DIR HARDENING(0|1)
Exit 77 (skipped) when the build is not hardened (a sanitizer or fuzz build) or binutils is
missing.
"""
import os
import shutil
import subprocess
import sys
import unittest

BUILD, HARDENED = sys.argv[1], sys.argv[2] == "1"


def run(*argv):
    return subprocess.run(argv, capture_output=True, text=True, check=True).stdout


class Hardening(unittest.TestCase):
    def check(self, binary):
        path = os.path.join(BUILD, "bin", binary)
        self.assertIn("DYN (Position-Independent Executable file)", run("readelf", "-hW", path))
        dynamic = run("readelf", "-dW", path)
        self.assertIn("BIND_NOW", dynamic, f"{binary}: -Wl,-z,now")
        self.assertIn("PIE", dynamic)
        self.assertIn("GNU_RELRO", run("readelf", "-lW", path), f"{binary}: -Wl,-z,relro")
        imported = run("nm", "-D", "--undefined-only", path)
        self.assertIn("__stack_chk_fail", imported, f"{binary}: -fstack-protector-strong")
        checked = [line.split()[-1] for line in imported.splitlines() if "_chk@" in line]
        self.assertTrue(checked, f"{binary}: -D_FORTIFY_SOURCE=2 (no __*_chk function)")

    def test_the_daemon(self):
        self.check("contourd")

    def test_the_virtual_cell(self):
        if not os.path.exists(os.path.join(BUILD, "bin", "contour-cell")):
            self.skipTest("the virtual cell is not built")
        self.check("contour-cell")


if __name__ == "__main__":
    if not HARDENED or not (shutil.which("readelf") and shutil.which("nm")):
        print("hardening_test: skipped (build not hardened, or no binutils)")
        sys.exit(77)
    unittest.main(argv=[sys.argv[0]], verbosity=2)
