"""The cycle reads as its header says (include/contourd/runtime/cycle.hpp), held on the sources:

- run_once() is the header's list of stages, in its order, and nothing else;
- each stage is a private method of Cycle taking the cycle's Trace;
- the predictive mode is one collaborator: cycle.cpp checks no `prediction.enabled` and touches
  no predictor but through PredictiveMode;
- what the link did is reported by LinkReport: cycle.cpp reads none of the link's counters, and
  Cycle keeps no member that only remembers what was last seen.

Each check is also run on a scratch copy with one violation, to show it fails.

    cycle_shape_test.py SOURCE_DIR
"""
import os
import re
import sys
import unittest

SOURCE = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else None
HEADER = os.path.join(SOURCE or "", "include", "contourd", "runtime", "cycle.hpp")
IMPLEMENTATION = os.path.join(SOURCE or "", "src", "runtime", "cycle.cpp")

STAGE_LINE = re.compile(r"^//   ([a-z_]+)\s{2,}\S")
STATEMENT = re.compile(r"^(?:if \(!(\w+)\(t\)\) return;|(\w+)\(t\);)(?:\s*//.*)?$")
# What the link's own statistics count: the link's report, not the cycle, reads them.
LINK_COUNTERS = ("protocol_errors", "foreign_datagrams", "bad_datagrams", "messages_lost",
                 "seq_gaps", "connects", "status_frames")
REMEMBERING = re.compile(r"(seen|_was_|was_down|was_late|^at_)")


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def header_stages(header):
    """The stage names the header's comment lists, in order."""
    lines = header.splitlines()
    start = next(i for i, l in enumerate(lines) if "is these stages" in l)
    stages = []
    for line in lines[start + 1:]:
        if not line.startswith("//"):
            break
        m = STAGE_LINE.match(line)
        if m:
            stages.append(m.group(1))
    return stages


def function_body(source, signature):
    """The lines between `signature {` and its closing brace at the start of a line."""
    begin = source.index(signature + " {") + len(signature) + 2
    end = source.index("\n}\n", begin)
    return [l.strip() for l in source[begin:end].splitlines() if l.strip()]


def run_once_problems(header, implementation):
    """What keeps run_once() from being the header's stage list and nothing else."""
    problems, called = [], []
    for line in function_body(implementation, "void Cycle::run_once()"):
        if line == "Trace t;":
            continue
        m = STATEMENT.match(line)
        if not m:
            problems.append(f"run_once() does more than call a stage: {line}")
            continue
        called.append(m.group(1) or m.group(2))
    stages = header_stages(header)
    if called != stages:
        problems.append(f"run_once() calls {called}; the header lists {stages}")
    for stage in stages:
        if not re.search(rf"\b(?:bool|void) {stage}\((?:const )?Trace& t\);", header):
            problems.append(f"the stage {stage} is no method of Cycle taking the Trace")
    return problems


def prediction_problems(implementation):
    problems = []
    for word in ("prediction.enabled", "ToolPredictor", "predictor_"):
        count = implementation.count(word)
        if count:
            problems.append(f"cycle.cpp names {word} {count} time(s)")
    return problems


def link_report_problems(header, implementation):
    problems = []
    for counter in LINK_COUNTERS:
        if re.search(rf"\.{counter}\b", implementation):
            problems.append(f"cycle.cpp reads the link's {counter}")
    cycle = header[header.index("class Cycle {"):]
    cycle = cycle[:cycle.index("\n};\n")]
    members = re.findall(r"^  [\w:<>]+[&*]? (\w+_)(?: = [^;]*|\{[^;]*\})?;", cycle, re.M)
    for member in members:
        if REMEMBERING.search(member):
            problems.append(f"Cycle keeps {member}, which only remembers what it saw last")
    return problems


class CycleShape(unittest.TestCase):
    def setUp(self):
        self.header = read(HEADER)
        self.implementation = read(IMPLEMENTATION)

    def test_the_header_lists_the_stages(self):
        self.assertGreaterEqual(len(header_stages(self.header)), 10)

    def test_run_once_is_the_headers_stage_list_and_nothing_else(self):
        self.assertEqual(run_once_problems(self.header, self.implementation), [])

    def test_the_predictive_mode_is_one_collaborator(self):
        self.assertEqual(prediction_problems(self.implementation), [])

    def test_what_the_link_did_is_the_link_reports_business(self):
        self.assertEqual(link_report_problems(self.header, self.implementation), [])


class TheChecksCatchViolations(unittest.TestCase):
    def setUp(self):
        self.header = read(HEADER)
        self.implementation = read(IMPLEMENTATION)
        self.first = header_stages(self.header)[0]

    def with_run_once(self, body):
        start = self.implementation.index("void Cycle::run_once() {")
        end = self.implementation.index("\n}\n", start)
        return self.implementation[:start] + "void Cycle::run_once() {\n" + body + \
            self.implementation[end:]

    def test_a_statement_that_is_no_stage_fails(self):
        body = "\n".join(f"  {s}(t);" for s in header_stages(self.header))
        bad = self.with_run_once("  if (start_ns_ == 0) start_ns_ = 1;\n" + body)
        self.assertIn("run_once() does more than call a stage: if (start_ns_ == 0) start_ns_ = 1;",
                      run_once_problems(self.header, bad))

    def test_stages_out_of_the_headers_order_fail(self):
        stages = header_stages(self.header)
        swapped = [stages[1], stages[0]] + stages[2:]
        bad = self.with_run_once("\n".join(f"  {s}(t);" for s in swapped))
        self.assertTrue(any("the header lists" in p for p in run_once_problems(self.header, bad)))

    def test_a_check_of_prediction_enabled_fails(self):
        bad = self.implementation + "\nbool on(const config::Config& c) { return c.prediction.enabled; }\n"
        self.assertEqual(prediction_problems(bad), ["cycle.cpp names prediction.enabled 1 time(s)"])

    def test_a_member_that_remembers_what_was_seen_fails(self):
        bad = self.header.replace("  CycleStats stats_;\n",
                                  "  CycleStats stats_;\n  std::uint64_t connects_seen_ = 0;\n")
        self.assertIn("Cycle keeps connects_seen_, which only remembers what it saw last",
                      link_report_problems(bad, self.implementation))

    def test_reading_a_link_counter_fails(self):
        bad = self.implementation + "\nauto n = dev_.link.stats().protocol_errors;\n"
        self.assertIn("cycle.cpp reads the link's protocol_errors",
                      link_report_problems(self.header, bad))


if __name__ == "__main__":
    unittest.main()
