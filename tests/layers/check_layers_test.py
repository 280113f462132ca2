"""tools/check-layers on scratch trees: it passes a tree that follows its graph and names each
kind of violation (a wrong-way include, a climbing include, another folder's header by its bare
name, a wrong-way link, a cycle, a folder that is no room, a room reaching one it must never
reach, a stale README map) with the file and line, rooms inside another room's folder (the
cell's) included; and each start-up error shape that is not util::Result (a variant result, a
std::string& error out-parameter, a throw), but not std::logic_error, not words in comments or
strings, not the RAPID engine's own errors."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else None
CHECK = os.path.join(SOURCE or "", "tools", "check-layers")

LAYERS = """\
# room  may use
util
io      util
runtime io util
"""


class ScratchTree:
    def __init__(self):
        self.root = tempfile.mkdtemp(prefix="check-layers-")
        self.write("tools/layers.txt", LAYERS)
        self.write("include/contourd/util/time.hpp", "#pragma once\n")
        self.write("include/contourd/io/link.hpp", '#pragma once\n#include "contourd/util/time.hpp"\n')
        self.write("src/io/link.cpp", '#include "contourd/io/link.hpp"\n#include <vector>\n')
        self.write("src/io/CMakeLists.txt",
                   "add_library(contourd_io STATIC link.cpp)\n"
                   "target_link_libraries(contourd_io PUBLIC contourd_util)\n")
        self.write("src/runtime/cycle.cpp", '#include "contourd/io/link.hpp"\n')
        self.write("README.md", "# map\n" + self.rendered_map())

    def write(self, rel, text):
        path = os.path.join(self.root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)

    def rendered_map(self):
        out = subprocess.run([sys.executable, CHECK, "--root", self.root, "--print-map"],
                             capture_output=True, text=True, check=True).stdout
        return ("<!-- layers: begin (tools/check-layers --print-map) -->\n" + out +
                "<!-- layers: end -->\n")

    def check(self):
        p = subprocess.run([sys.executable, CHECK, "--root", self.root],
                           capture_output=True, text=True)
        return p.returncode, p.stdout

    def remove(self):
        shutil.rmtree(self.root)


class CheckLayers(unittest.TestCase):
    def setUp(self):
        self.tree = ScratchTree()
        self.addCleanup(self.tree.remove)

    def test_a_tree_that_follows_the_graph_passes(self):
        status, out = self.tree.check()
        self.assertEqual(status, 0, out)

    def test_a_wrong_way_include_fails_naming_file_and_line(self):
        self.tree.write("src/io/link.cpp",
                        '#include "contourd/io/link.hpp"\n#include "contourd/runtime/cycle.hpp"\n')
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("src/io/link.cpp:2: room 'io' includes contourd/runtime/cycle.hpp; "
                      "'io' may use: util (tools/layers.txt)", out)

    def test_a_public_header_may_not_reach_up_either(self):
        self.tree.write("include/contourd/util/time.hpp", '#include <contourd/io/link.hpp>\n')
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("include/contourd/util/time.hpp:1: room 'util' includes contourd/io/link.hpp",
                      out)

    def test_an_include_that_climbs_out_of_its_folder_fails(self):
        self.tree.write("src/runtime/cycle.cpp", '#include "../io/private.hpp"\n')
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("src/runtime/cycle.cpp:1: #include \"../io/private.hpp\" climbs out", out)

    def test_a_wrong_way_link_fails(self):
        self.tree.write("src/io/CMakeLists.txt",
                        "add_library(contourd_io STATIC link.cpp)\n"
                        "target_link_libraries(contourd_io\n  PUBLIC contourd_util contourd_runtime)\n")
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("src/io/CMakeLists.txt:2: room 'io' links contourd_runtime", out)

    def test_a_cycle_in_the_graph_fails(self):
        self.tree.write("tools/layers.txt", "util runtime\nio util\nruntime io util\n")
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("in a cycle", out)

    def test_a_folder_that_is_no_room_fails(self):
        self.tree.write("src/misc/thing.cpp", "\n")
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("src/misc: a folder that is no room", out)

    def test_a_room_that_reaches_a_room_it_must_never_reach_fails_naming_the_way(self):
        self.tree.write("tools/layers.txt", "util\nio util\nruntime io util\nhmi runtime !io\n")
        self.tree.write("README.md", "# map\n" + self.tree.rendered_map())
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("tools/layers.txt: room 'hmi' reaches 'io' (hmi -> runtime -> io), which it "
                      "must never reach", out)

    def test_a_room_kept_apart_from_another_passes_and_the_map_says_so(self):
        self.tree.write("tools/layers.txt", LAYERS + "hmi io !runtime\n")
        self.tree.write("README.md", "# map\n" + self.tree.rendered_map())
        self.assertIn("hmi     ─► io (never runtime, not even through them)",
                      self.tree.rendered_map())
        status, out = self.tree.check()
        self.assertEqual(status, 0, out)

    def test_a_stale_readme_map_fails(self):
        self.tree.write("tools/layers.txt", LAYERS + "daemon runtime\n")
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("README.md: the dependency map differs from tools/layers.txt", out)


NESTED = LAYERS + """\
cell/geometry
cell/rapid    cell/geometry
cell/sim      cell/geometry
cell          cell/geometry cell/rapid cell/sim util
"""


class NestedRooms(unittest.TestCase):
    """The cell's shape: rooms in src/cell/ROOM and include/contourd/cell/ROOM, and the program
    in the rest of src/cell."""

    def setUp(self):
        self.tree = ScratchTree()
        self.addCleanup(self.tree.remove)
        t = self.tree
        t.write("tools/layers.txt", NESTED)
        t.write("include/contourd/cell/geometry/pose.hpp", "#pragma once\n")
        t.write("src/cell/geometry/pose.cpp", '#include "contourd/cell/geometry/pose.hpp"\n')
        t.write("include/contourd/cell/rapid/engine.hpp",
                '#pragma once\n#include "contourd/cell/geometry/pose.hpp"\n')
        t.write("src/cell/rapid/lexer.hpp", "#pragma once\n")
        t.write("src/cell/rapid/lexer.cpp",
                '#include "lexer.hpp"\n#include "contourd/cell/rapid/engine.hpp"\n')
        t.write("src/cell/rapid/CMakeLists.txt",
                "add_library(contourd_cell_rapid STATIC lexer.cpp)\n"
                "target_link_libraries(contourd_cell_rapid PUBLIC contourd_cell_geometry)\n")
        t.write("include/contourd/cell/sim/surface.hpp", "#pragma once\n")
        t.write("src/cell/sim/surface.cpp", '#include "contourd/cell/sim/surface.hpp"\n')
        t.write("src/cell/controller.hpp", "#pragma once\n")
        t.write("src/cell/main.cpp", '#include "controller.hpp"\n'
                '#include "contourd/cell/rapid/engine.hpp"\n#include "contourd/cell/sim/surface.hpp"\n')
        t.write("src/cell/CMakeLists.txt",
                "add_subdirectory(rapid)\nadd_library(contourd_cell STATIC main.cpp)\n"
                "target_link_libraries(contourd_cell PUBLIC contourd_cell_rapid contourd_cell_sim)\n")
        t.write("README.md", "# map\n" + t.rendered_map())

    def test_a_tree_with_rooms_inside_a_room_passes(self):
        status, out = self.tree.check()
        self.assertEqual(status, 0, out)

    def test_the_map_shows_the_second_product_after_the_first(self):
        lines = [line.split()[0] for line in self.tree.rendered_map().splitlines()[2:-1]]
        self.assertEqual(lines, ["runtime", "io", "util", "cell", "cell/rapid", "cell/sim",
                                 "cell/geometry"])

    def test_the_engine_may_not_include_the_simulator(self):
        self.tree.write("src/cell/rapid/lexer.cpp",
                        '#include "lexer.hpp"\n#include "contourd/cell/sim/surface.hpp"\n')
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("src/cell/rapid/lexer.cpp:2: room 'cell/rapid' includes "
                      "contourd/cell/sim/surface.hpp; 'cell/rapid' may use: cell/geometry", out)

    def test_a_header_of_another_folder_by_its_bare_name_fails(self):
        self.tree.write("src/cell/rapid/lexer.cpp", '#include "lexer.hpp"\n#include "surface.hpp"\n')
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn('src/cell/rapid/lexer.cpp:2: #include "surface.hpp" reaches '
                      'include/contourd/cell/sim/surface.hpp by its bare name', out)

    def test_a_private_header_of_the_program_fails_in_an_inner_room(self):
        self.tree.write("src/cell/sim/surface.cpp", '#include "controller.hpp"\n')
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn('src/cell/sim/surface.cpp:1: #include "controller.hpp" is not beside this '
                      "file but src/cell/controller.hpp is: another folder's private header", out)

    def test_an_inner_room_linking_the_outer_room_fails(self):
        self.tree.write("src/cell/rapid/CMakeLists.txt",
                        "add_library(contourd_cell_rapid STATIC lexer.cpp)\n"
                        "target_link_libraries(contourd_cell_rapid PUBLIC contourd_cell_sim)\n")
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn("src/cell/rapid/CMakeLists.txt:2: room 'cell/rapid' links contourd_cell_sim",
                      out)

    def test_a_header_that_names_no_room_fails(self):
        self.tree.write("src/cell/main.cpp", '#include "contourd/cell/pose.hpp"\n')
        status, out = self.tree.check()
        self.assertEqual(status, 1)
        self.assertIn('src/cell/main.cpp:1: #include "contourd/cell/pose.hpp" names no room', out)


class StartupErrors(unittest.TestCase):
    """Every fallible start-up path returns util::Result: other shapes fail, by file and line."""

    def setUp(self):
        self.tree = ScratchTree()
        self.addCleanup(self.tree.remove)

    def failing(self, text, path="src/io/link.cpp"):
        self.tree.write(path, '#include "contourd/io/link.hpp"\n' + text)
        status, out = self.tree.check()
        self.assertEqual(status, 1, out)
        return out

    def test_a_variant_of_a_unique_ptr_fails(self):
        out = self.failing("struct Link;\nusing OpenResult =\n"
                           "    std::variant<std::unique_ptr<Link>, std::string>;\n")
        self.assertIn("src/io/link.cpp:4: a variant<std::unique_ptr<Link>, std::string> result; "
                      "return util::Result", out)

    def test_a_variant_of_a_unique_ptr_and_an_error_struct_fails(self):
        out = self.failing("std::variant<std::unique_ptr<Cell>, CreateError> create();\n",
                           "include/contourd/io/link.hpp")
        self.assertIn("include/contourd/io/link.hpp:2: a variant<std::unique_ptr<Cell>, "
                      "CreateError> result", out)

    def test_a_variant_ending_in_a_message_fails(self):
        out = self.failing("std::variant<std::vector<std::pair<int, std::string>>, std::string> "
                           "list(const std::string& root);\n")
        self.assertIn("src/io/link.cpp:2: a variant<std::vector<std::pair<int, std::string>>, "
                      "std::string> result", out)

    def test_a_string_error_out_parameter_fails(self):
        out = self.failing("bool resolve(const std::string& host, std::string& error);\n"
                           "bool find(std::string &path, std::string *why);\n"
                           "void env(std::string& warning);\n")
        self.assertIn("src/io/link.cpp:2: a std::string out-parameter 'error'", out)
        self.assertIn("src/io/link.cpp:3: a std::string out-parameter 'why'", out)
        self.assertIn("src/io/link.cpp:4: a std::string out-parameter 'warning'", out)
        self.assertNotIn("'path'", out)

    def test_a_throw_fails(self):
        out = self.failing("Link::Link() {\n  if (!ok) throw std::runtime_error(\"no link\");\n}\n"
                           "void again() { throw; }\n"
                           "long f() { long n = 1'000; if (late) throw Late(n); return n; }\n")
        self.assertIn("src/io/link.cpp:3: a throw; return util::Result", out)
        self.assertIn("src/io/link.cpp:5: a throw", out)
        self.assertIn("src/io/link.cpp:6: a throw", out)

    def test_a_logic_error_words_and_const_references_pass(self):
        self.tree.write("src/io/link.cpp",
                        '#include "contourd/io/link.hpp"\n'
                        "// operator++ would throw; variant<std::unique_ptr<X>, s>\n"
                        "/* std::string& error */\n"
                        "void f(const std::string& error) {\n"
                        '  log("throw std::runtime_error(x), std::string& error");\n'
                        "  if (twice) throw std::logic_error(\"called from the pump thread\");\n"
                        "  std::rethrow_exception(e);\n"
                        "}\n"
                        "std::variant<Sine, Profile, Grid> shape;\n"
                        "std::variant<double, std::string, Record> value;\n")
        status, out = self.tree.check()
        self.assertEqual(status, 0, out)

    def test_the_rapid_engine_raises_its_own_errors(self):
        t = self.tree
        t.write("tools/layers.txt", NESTED)
        t.write("include/contourd/cell/geometry/pose.hpp", "#pragma once\n")
        t.write("src/cell/rapid/errors.cpp", "void raise() { throw RapidError(41); }\n")
        t.write("src/cell/main.cpp", "int main() { throw 1; }\n")
        t.write("README.md", "# map\n" + t.rendered_map())
        status, out = t.check()
        self.assertEqual(status, 1, out)
        self.assertIn("src/cell/main.cpp:1: a throw", out)
        self.assertNotIn("src/cell/rapid", out)


if __name__ == "__main__":
    unittest.main()
