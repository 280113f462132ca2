"""tools/harness/protocol.py: the frame layout parsed from rapid/PROTOCOL.md decodes the
document's own hex test vectors (C1, C2, S1, the ones tests/protocol checks the C++ codec
against) to the values the document states for them; a document the parser cannot read fails
with a message naming PROTOCOL.md and the table."""
import math
import os
import re
import struct
import sys
import unittest

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))

from harness import paths, protocol  # noqa: E402

with open(paths.PROTOCOL_MD, encoding="utf-8") as f:
    DOCUMENT = f.read()

UNITS = {"°": "deg"}  # how the vectors' value column writes a unit of the layout tables


def hex_block(body):
    """The bytes of the section's ```hex block, read like tests/protocol/frames_test.cpp does
    (text after '|' is a note, "08:" an offset label), with each label checked."""
    m = re.search(r"^```hex\n(.*?)^```", body, re.S | re.M)
    if not m:
        raise AssertionError("no ```hex block")
    out = bytearray()
    for line in m.group(1).splitlines():
        for word in line.split("|", 1)[0].split():
            if word.endswith(":"):
                assert int(word[:-1]) == len(out), f"offset label {word} at byte {len(out)}"
            else:
                assert len(word) == 2, f"bad hex byte {word!r}"
                out.append(int(word, 16))
    return bytes(out)


def number(text):
    return float(text.replace("−", "-"))


def stated_values(body, frame):
    """{field: (value text, bytes text or None)} the section states: its field | bytes | value
    table, or else the sentence after the hex block ("seq 42; ddx = ddy = 0; move time 0.15 s;
    flags STOP.")."""
    for t in protocol.tables(body):
        if [c.lower() for c in t[0]] == ["field", "bytes", "value"]:
            return {protocol.field_name(f): (v, b.strip("`")) for f, b, v in t[1:]}
    prose = body.split("```", 2)[2].strip().split("\n\n", 1)[0].replace("\n", " ")
    sentence = re.split(r"\.\s", prose, 1)[0]
    names = sorted(frame.fields, key=len, reverse=True)
    out = {}
    for clause in sentence.split(";"):
        clause = clause.strip()
        if "=" in clause:
            *fields, value = (p.strip() for p in clause.split("="))
            for f in fields:
                out[protocol.field_name(f)] = (value, None)
            continue
        words = protocol.field_name(clause)
        name = next((n for n in names if words.startswith(n + "_")), None)
        if name is None:
            raise AssertionError(f"cannot read the statement {clause!r}")
        out[name] = (clause[len(name):].strip(), None)
    return out


def expected(frame, name, text):
    """(value, unit or None) of a value as the document writes it: "0x31435443", "7",
    "−2.25 mm", "0.75°", "MOTION", "0.15 s (binary32 0x3E19999A = 0.150000006)"."""
    text = text.split("(", 1)[0].strip()
    if name == "flags":
        if text == "none":
            return 0, None
        value = 0
        for flag in text.split("|"):
            value |= frame.flags[flag.strip()]
        return value, None
    if re.fullmatch(r"0x[0-9A-Fa-f]+", text):
        return int(text, 16), None
    m = re.fullmatch(r"([−-]?[0-9.]+)\s*(\S*)", text)
    if not m:
        raise AssertionError(f"{name}: cannot read the value {text!r}")
    unit = UNITS.get(m.group(2), m.group(2)) or None
    if frame.fields[name].type == "f32":
        # The document states the decimal value; the wire holds its nearest binary32.
        return struct.unpack("<f", struct.pack("<f", number(m.group(1))))[0], unit
    return int(m.group(1)), unit


def vectors():
    """[(name, title, Frame, bytes, body)] of the "### X: kind, ..." sections under "## Test
    vectors", in document order."""
    doc = protocol.sections(DOCUMENT)
    out = []
    for heading in re.findall(r"^### (.+)$", doc["Test vectors"], re.M):
        name, title = heading.split(":", 1)
        kind = title.split()[0].strip(",")  # "command, MOTION step, seq 1", "status before ..."
        frame = {"command": protocol.COMMAND, "status": protocol.STATUS,
                 "path": protocol.PATH}[kind]
        out.append((name, heading, frame, hex_block(doc[heading]), doc[heading]))
    return out


class LayoutTest(unittest.TestCase):
    def test_the_names_the_soak_relies_on(self):
        # Names only: the numbers are the document's (the vectors below check them).
        for frame in (protocol.COMMAND, protocol.STATUS):
            self.assertEqual(frame.size, protocol.FRAME_SIZE)
            self.assertEqual(list(frame.fields)[:2], ["magic", "seq"])
            self.assertIn("flags", frame.fields)
        self.assertEqual(set(protocol.COMMAND.flags), {"MOTION", "STOP"})
        self.assertEqual(set(protocol.STATUS.flags), {"MOVING", "WATCHDOG", "REJECTED"})
        self.assertNotEqual(protocol.COMMAND.magic, protocol.STATUS.magic)
        # The path frame (v1.1) has the status frame's layout and no flag bits.
        self.assertEqual(protocol.PATH.size, protocol.FRAME_SIZE)
        self.assertEqual({n: (f.offset, f.type) for n, f in protocol.PATH.fields.items()},
                         {n: (f.offset, f.type) for n, f in protocol.STATUS.fields.items()})
        self.assertEqual(protocol.PATH.flags, {})
        self.assertNotIn(protocol.PATH.magic, (protocol.COMMAND.magic, protocol.STATUS.magic))

    def test_encode_then_decode(self):
        frame = protocol.COMMAND.encode(seq=9, dz=1.5, flags=protocol.COMMAND.flags["STOP"])
        d = protocol.COMMAND.decode(frame)
        self.assertEqual((d["magic"], d["seq"], d["dz"], d["flags"]),
                         (protocol.COMMAND.magic, 9, 1.5, 2))
        changed = bytearray(frame)
        protocol.COMMAND.write(changed, "seq", 10)
        self.assertEqual(protocol.COMMAND.read(changed, "seq"), 10)


class VectorTest(unittest.TestCase):
    def test_the_document_has_c1_c2_s1_p1_in_order(self):
        # The order tests/protocol/frames_test.cpp reads the hex blocks in.
        self.assertEqual([v[0] for v in vectors()], ["C1", "C2", "S1", "P1"])

    def test_vectors_decode_to_the_stated_values(self):
        for name, heading, frame, data, body in vectors():
            with self.subTest(vector=heading):
                self.assertEqual(len(data), protocol.FRAME_SIZE)
                decoded = frame.decode(data)
                self.assertEqual(decoded["magic"], frame.magic)
                stated = stated_values(body, frame)
                self.assertEqual(set(frame.fields) - {"magic"}, set(stated) - {"magic"},
                                 "every field's value is stated")
                for field, (text, byte_text) in stated.items():
                    value, unit = expected(frame, field, text)
                    self.assertEqual(decoded[field], value, f"{field}: {text}")
                    if unit is not None:
                        self.assertEqual(unit, frame.fields[field].unit, f"{field}: unit")
                    if byte_text is not None:
                        f = frame.fields[field]
                        self.assertEqual(data[f.offset:f.offset + f.size],
                                         bytes.fromhex(byte_text), f"{field}: bytes")
                self.assertTrue(math.isfinite(decoded.get("move_time", 0.0)))

    def test_c1_move_time_is_the_binary32_the_document_names(self):
        c1 = vectors()[0]
        self.assertEqual(struct.pack("<f", c1[2].decode(c1[3])["move_time"]),
                         struct.pack("<I", 0x3E19999A))


class BrokenDocumentTest(unittest.TestCase):
    def assert_fails(self, text, *fragments):
        with self.assertRaises(protocol.ProtocolDocError) as caught:
            protocol.load(text, "rapid/PROTOCOL.md")
        for fragment in ("PROTOCOL.md",) + fragments:
            self.assertIn(fragment, str(caught.exception))

    def test_missing_column_names_the_table(self):
        self.assert_fails(DOCUMENT.replace("| offset | type | field | unit | meaning |",
                                           "| offset | type | name | unit | meaning |", 1),
                          "Command frame, PC → robot", "offset | type | field | unit | meaning")

    def test_a_gap_between_fields_names_the_table_and_the_field(self):
        self.assert_fails(DOCUMENT.replace("| 36 | u32 | clock |", "| 37 | u32 | clock |"),
                          "Status frame, robot → PC", "clock")

    def test_unknown_type_is_an_error(self):
        self.assert_fails(DOCUMENT.replace("| 8 | f32 | ddx |", "| 8 | f64 | ddx |"),
                          "Command frame, PC → robot", "ddx")

    def test_flag_value_not_its_bit(self):
        self.assert_fails(DOCUMENT.replace("| 2 | 4 | REJECTED |", "| 2 | 3 | REJECTED |"),
                          "Status frame, robot → PC", "REJECTED")

    def test_missing_section(self):
        self.assert_fails(DOCUMENT.replace("## Status frame, robot → PC", "## Status"),
                          "Status frame, robot → PC")

    def test_magic_not_its_bytes(self):
        self.assert_fails(DOCUMENT.replace("`0x31435443`", "`0x31435444`", 1),
                          "Command frame, PC → robot", "magic")

    def test_the_real_document_loads(self):
        command, status, path, size = protocol.load(DOCUMENT)
        self.assertEqual((command.magic, status.magic, path.magic, size),
                         (protocol.COMMAND.magic, protocol.STATUS.magic, protocol.PATH.magic,
                          protocol.FRAME_SIZE))

    def test_a_path_magic_equal_to_the_status_magic_is_an_error(self):
        self.assert_fails(DOCUMENT.replace("`0x31505443`, the bytes `C T P 1`",
                                           "`0x31535443`, the bytes `C T S 1`", 1),
                          "same magic")


if __name__ == "__main__":
    unittest.main()
