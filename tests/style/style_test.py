"""The tree's two style rules that a build does not check, held by ctest:

- test files follow one naming convention: a file under tests/ that holds tests (GoogleTest
  TEST, TEST_F, TEST_P, TYPED_TEST; Python unittest.TestCase or a test script run by ctest) is
  named *_test.cpp or *_test.py, and nothing under tests/ is named test_*;
- clang-format (.clang-format) leaves every C++ source in git unchanged.

    style_test.py SOURCE_DIR
"""
import os
import re
import shutil
import subprocess
import sys
import unittest

SOURCE = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else None
GTEST = re.compile(r"^\s*(TEST|TEST_F|TEST_P|TYPED_TEST|TYPED_TEST_P)\s*\(", re.M)
UNITTEST = re.compile(r"^class \w+\((unittest\.)?TestCase\):", re.M)


def tracked(*patterns):
    out = subprocess.run(["git", "-C", SOURCE, "ls-files", "--", *patterns],
                         capture_output=True, text=True, check=True).stdout
    return [p for p in out.splitlines() if os.path.exists(os.path.join(SOURCE, p))]


def ctest_scripts():
    """The Python files that tests/**/CMakeLists.txt hands to ctest as tests."""
    scripts = set()
    for cmake in tracked("tests/*CMakeLists.txt", "tests/**/CMakeLists.txt"):
        folder = os.path.dirname(cmake)
        with open(os.path.join(SOURCE, cmake), encoding="utf-8") as f:
            text = f.read()
        for name in re.findall(r"\$\{CMAKE_CURRENT_SOURCE_DIR\}/([\w./-]+\.py)", text):
            scripts.add(os.path.normpath(os.path.join(folder, name)))
    return scripts


class TestFileNames(unittest.TestCase):
    def test_every_file_with_tests_is_named_something_test(self):
        wrong = []
        for path in tracked("tests/*.cpp", "tests/**/*.cpp"):
            with open(os.path.join(SOURCE, path), encoding="utf-8", errors="replace") as f:
                if GTEST.search(f.read()) and not path.endswith("_test.cpp"):
                    wrong.append(path)
        scripts = ctest_scripts()
        for path in tracked("tests/*.py", "tests/**/*.py"):
            with open(os.path.join(SOURCE, path), encoding="utf-8", errors="replace") as f:
                holds_tests = bool(UNITTEST.search(f.read())) or path in scripts
            if holds_tests and not path.endswith("_test.py"):
                wrong.append(path)
        self.assertEqual(wrong, [], "files holding tests must be named *_test.cpp or *_test.py")

    def test_no_file_under_tests_is_named_test_something(self):
        wrong = [p for p in tracked("tests/*", "tests/**") if os.path.basename(p).startswith("test_")]
        self.assertEqual(wrong, [], "the convention is NAME_test, not test_NAME")

    def test_the_check_sees_the_tests(self):
        self.assertGreater(len(tracked("tests/**/*_test.cpp")), 40)
        self.assertGreater(len(ctest_scripts()), 10)


class Format(unittest.TestCase):
    def test_clang_format_leaves_every_cpp_source_unchanged(self):
        tool = shutil.which("clang-format")
        self.assertIsNotNone(tool, "clang-format is not installed (tools/install-deps installs it)")
        files = tracked("*.cpp", "*.hpp", "*.h", "*.cc")
        self.assertGreater(len(files), 300)
        p = subprocess.run([tool, "--dry-run", "-Werror", "--style=file", *files], cwd=SOURCE,
                           capture_output=True, text=True)
        unformatted = sorted({line.split(":", 1)[0] for line in p.stderr.splitlines()
                              if ": error: " in line})
        self.assertEqual(p.returncode, 0, "clang-format would change these files (run "
                         "clang-format -i on them):\n" + "\n".join(unformatted or [p.stderr]))


if __name__ == "__main__":
    unittest.main()
