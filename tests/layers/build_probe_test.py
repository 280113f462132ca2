"""The build itself refuses an include against tools/layers.txt, not only tools/check-layers.

For every room with sources in the build, a probe file is compiled (syntax only) with the exact
flags of one of that room's sources, as if it sat beside it: a public header of a room it may not
use (directly or through the rooms it may use) must not be found, a public header of a room it may
use must be; and in the RAPID engine (src/cell/rapid) neither the simulator's header by its bare
name ("surface.hpp") nor by its room path compiles. Needs the build tree's compile_commands.json.

    build_probe_test.py SOURCE_DIR BINARY_DIR
"""
import importlib.machinery
import importlib.util
import json
import os
import shlex
import subprocess
import sys
import tempfile
import unittest
from concurrent.futures import ThreadPoolExecutor

SOURCE = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else None
BINARY = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else None


def load_check_layers():
    path = os.path.join(SOURCE, "tools", "check-layers")
    loader = importlib.machinery.SourceFileLoader("check_layers", path)
    spec = importlib.util.spec_from_loader("check_layers", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def closure(rooms, room):
    """The rooms `room` may use, directly or through them."""
    seen, todo = set(), list(rooms[room])
    while todo:
        r = todo.pop()
        if r not in seen:
            seen.add(r)
            todo.extend(rooms[r])
    return seen


def public_header(room):
    """One public header of `room` as it is included (contourd/ROOM/x.hpp), or None."""
    top = os.path.join(SOURCE, "include", "contourd", room)
    if not os.path.isdir(top):
        return None
    for name in sorted(os.listdir(top)):
        if name.endswith(".hpp"):
            return f"contourd/{room}/{name}"
    return None


class Compiler:
    """The flags of one source file, reused for a probe placed beside it."""

    def __init__(self, entry):
        words = shlex.split(entry["command"])
        # A launcher (ccache through cmake -E env) may come first: start at the compiler.
        start = max(i for i, w in enumerate(words) if w.endswith(("c++", "g++", "clang++",
                                                                 "clang++-14")))
        words = words[start:]
        flags, skip = [], False
        for i, w in enumerate(words[1:], 1):
            if skip:
                skip = False
                continue
            if w in ("-o", "-c", "-MF", "-MT", "-MQ"):
                skip = True
                continue
            if w in ("-MD", "-MMD") or w == entry["file"]:
                continue
            flags.append(w)
        self.argv = [words[0]] + flags
        self.directory = entry["directory"]
        self.beside = os.path.dirname(entry["file"])

    def compiles(self, text):
        with tempfile.NamedTemporaryFile("w", suffix=".cpp", delete=False) as f:
            f.write(text)
        try:
            p = subprocess.run(self.argv + ["-iquote", self.beside, "-fsyntax-only", f.name],
                               cwd=self.directory, capture_output=True, text=True)
            return p.returncode == 0, p.stderr
        finally:
            os.unlink(f.name)


class BuildProbe(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.layers = load_check_layers()
        cls.rooms, _ = cls.layers.read_layers(os.path.join(SOURCE, "tools", "layers.txt"))
        with open(os.path.join(BINARY, "compile_commands.json"), encoding="utf-8") as f:
            entries = {os.path.realpath(e["file"]): e for e in json.load(f)}
        cls.compilers = {}
        for room in cls.rooms:
            for path in cls.layers.room_files(SOURCE, room, cls.rooms):
                entry = entries.get(os.path.realpath(path))
                if entry and path.endswith(".cpp"):
                    cls.compilers[room] = Compiler(entry)
                    break

    def test_every_room_sees_only_the_public_headers_it_may_use(self):
        probes = []
        for room, compiler in sorted(self.compilers.items()):
            usable = closure(self.rooms, room)
            allowed = next((h for h in map(public_header, sorted(self.rooms[room])) if h), None)
            forbidden = next((h for r in sorted(self.rooms) if r != room and r not in usable
                              for h in [public_header(r)] if h), None)
            if allowed:
                probes.append((room, compiler, allowed, True))
            if forbidden:
                probes.append((room, compiler, forbidden, False))
        self.assertGreater(len({p[0] for p in probes if not p[3]}), 8,
                           "too few rooms probed: is the build tree complete?")
        with ThreadPoolExecutor(max_workers=2) as pool:
            results = list(pool.map(lambda p: p[1].compiles(f'#include "{p[2]}"\n'), probes))
        for (room, _, header, expected), (ok, err) in zip(probes, results):
            with self.subTest(room=room, header=header):
                self.assertEqual(ok, expected,
                                 f"room {room}: #include \"{header}\" "
                                 f"{'did not compile' if expected else 'compiled'}\n{err[-2000:]}")

    def test_the_rapid_engine_cannot_reach_the_simulator(self):
        compiler = self.compilers.get("cell/rapid")
        if compiler is None:
            self.skipTest("the cell is not built (CONTOURD_BUILD_CELL=OFF)")
        ok, err = compiler.compiles('#include "lexer.hpp"\n#include "contourd/cell/rapid/engine.hpp"\n')
        self.assertTrue(ok, "the probe's own control did not compile:\n" + err)
        for probe in ('#include "surface.hpp"\n', '#include "contourd/cell/sim/surface.hpp"\n'):
            with self.subTest(probe=probe.strip()):
                ok, _ = compiler.compiles(probe)
                self.assertFalse(ok, probe.strip() + " compiled in src/cell/rapid")


if __name__ == "__main__":
    unittest.main()
