"""The robot link's frames (protocol v1.1), read from rapid/PROTOCOL.md at import time: the
tables "Command frame, PC → robot", "Status frame, robot → PC" and "Path frame, robot → PC"
(offset | type | field | unit | meaning) give each frame's fields, the flag tables (bit | value | name | meaning) its flag
bits, the magic row its magic, and "Transport and roles" the frame size. Nothing of the layout is
typed here; a document these rules cannot read is a ProtocolDocError naming the file and the
table, raised when this module is imported.

    from harness import protocol
    protocol.STATUS.read(frame, "seq"); protocol.COMMAND.flags["MOTION"]; protocol.FRAME_SIZE

Field names are the document's, lower case, spaces as "_" and "θ" as "theta_" ("dθx" is
"dtheta_x", "move time" "move_time"); flag names are the document's (MOTION, STOP, MOVING, ...).
"""
import re
import struct

from . import paths

COMMAND_TABLE = "Command frame, PC → robot"
STATUS_TABLE = "Status frame, robot → PC"
PATH_TABLE = "Path frame, robot → PC"
TRANSPORT_SECTION = "Transport and roles"
FIELD_COLUMNS = ["offset", "type", "field", "unit", "meaning"]
FLAG_COLUMNS = ["bit", "value", "name", "meaning"]
# The document's types: little-endian u32 and IEEE-754 binary32 ("Every field is little-endian").
TYPES = {"u32": "<I", "f32": "<f"}


class ProtocolDocError(RuntimeError):
    """rapid/PROTOCOL.md does not say what this module reads from it, in the expected form."""


def field_name(text):
    """The Python name of a field as the document writes it: "dθx" -> "dtheta_x"."""
    return text.strip().replace("θ", "theta_").replace(" ", "_").lower()


class Field:
    def __init__(self, name, offset, type_, unit, meaning):
        self.name, self.offset, self.type, self.unit, self.meaning = (name, offset, type_, unit,
                                                                      meaning)
        self.format = TYPES[type_]
        self.size = struct.calcsize(self.format)

    def __repr__(self):
        return f"Field({self.name!r}, offset {self.offset}, {self.type})"


class Frame:
    """One kind of frame: its magic, size, fields in wire order and flag bits."""

    def __init__(self, title, magic, size, fields, flags):
        self.title = title
        self.magic = magic
        self.size = size
        self.fields = {f.name: f for f in fields}
        self.flags = flags  # name -> bit value
        self.flags_mask = 0
        for value in flags.values():
            self.flags_mask |= value

    def offset(self, name):
        return self.fields[name].offset

    def read(self, frame, name):
        """The value of one field of a frame (bytes-like, at least `size` long)."""
        f = self.fields[name]
        return struct.unpack_from(f.format, frame, f.offset)[0]

    def write(self, frame, name, value):
        """Sets one field of a frame (a bytearray) in place."""
        f = self.fields[name]
        struct.pack_into(f.format, frame, f.offset, value)

    def decode(self, frame):
        """{field: value} of a whole frame, in wire order; a frame of the wrong size is an
        error (nothing else is checked)."""
        if len(frame) != self.size:
            raise ValueError(f"{self.title}: {len(frame)} bytes, expected {self.size}")
        return {name: self.read(frame, name) for name in self.fields}

    def encode(self, **values):
        """A frame with the given fields; the magic is the frame's, every other field 0."""
        frame = bytearray(self.size)
        values.setdefault("magic", self.magic)
        unknown = set(values) - set(self.fields)
        if unknown:
            raise KeyError(f"{self.title}: no field {', '.join(sorted(unknown))}")
        for name, value in values.items():
            self.write(frame, name, value)
        return bytes(frame)

    def __repr__(self):
        return f"Frame({self.title!r}, magic 0x{self.magic:08x}, {self.size} bytes)"


# --- reading the document ---------------------------------------------------------------------


def sections(text):
    """{heading: body} of the document's "##" and "###" sections (a "##" body holds its "###"
    subsections, headings included)."""
    out = {}
    open_ = []  # [(level, heading, lines)]
    for line in text.splitlines():
        m = re.match(r"^(#{2,3}) (.+)$", line)
        if m:
            level = len(m.group(1))
            while open_ and open_[-1][0] >= level:
                _, heading, body = open_.pop()
                out[heading] = "\n".join(body)
            for _, _, body in open_:
                body.append(line)  # a subsection's heading is part of its parent
            open_.append((level, m.group(2).strip(), []))
            continue
        for _, _, body in open_:
            body.append(line)
    while open_:
        _, heading, body = open_.pop()
        out[heading] = "\n".join(body)
    return out


def tables(body):
    """The Markdown tables of a section: [[header cells], [row cells], ...] each, without the
    |---| line."""
    out, current = [], None
    for line in body.splitlines():
        s = line.strip()
        if s.startswith("|"):
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", s.strip("|"))]
            if current is None:
                current = [cells]
                out.append(current)
            elif not all(re.fullmatch(r":?-+:?", c) for c in cells):
                current.append(cells)
        else:
            current = None
    return out


def _table(source, doc_sections, title, columns, what):
    if title not in doc_sections:
        raise ProtocolDocError(f"{source}: no section '{title}' (the table of the {what})")
    for t in tables(doc_sections[title]):
        if [c.lower() for c in t[0]] == columns:
            return t[1:]
    raise ProtocolDocError(f"{source}: table '{title}': no {what} table with the columns "
                           f"{' | '.join(columns)}")


def _frame(source, doc_sections, title, size, flags_required=True):
    where = f"{source}: table '{title}'"
    fields, magic = [], None
    for row in _table(source, doc_sections, title, FIELD_COLUMNS, "fields"):
        if len(row) != len(FIELD_COLUMNS):
            raise ProtocolDocError(f"{where}: row {' | '.join(row)}: not {len(FIELD_COLUMNS)} "
                                   "cells")
        offset, type_, name, unit, meaning = row
        if not offset.isdigit() or type_ not in TYPES or not name:
            raise ProtocolDocError(f"{where}: row {' | '.join(row)}: expected an offset, a type "
                                   f"({', '.join(TYPES)}) and a field name")
        fields.append(Field(field_name(name), int(offset), type_, unit, meaning))
        if fields[-1].name == "magic":
            m = re.search(r"`0x([0-9A-Fa-f]{8})`", meaning)
            if not m:
                raise ProtocolDocError(f"{where}: the magic row states no `0x...` value")
            magic = int(m.group(1), 16)
            m = re.search(r"the bytes `([^`]*)`", meaning)
            if m and struct.pack("<I", magic) != m.group(1).replace(" ", "").encode("ascii"):
                raise ProtocolDocError(f"{where}: magic 0x{magic:08x} is not the bytes "
                                       f"`{m.group(1)}` in wire order")
    if magic is None:
        raise ProtocolDocError(f"{where}: no magic field")
    at = 0
    for f in fields:
        if f.offset != at:
            raise ProtocolDocError(f"{where}: field {f.name} at offset {f.offset}, expected {at} "
                                   "(the fields are packed, in offset order)")
        at += f.size
    if at != size:
        raise ProtocolDocError(f"{where}: the fields end at byte {at}, the frame has {size}")
    names = [f.name for f in fields]
    if len(set(names)) != len(names) or "flags" not in names or "seq" not in names:
        raise ProtocolDocError(f"{where}: expected unique field names with seq and flags: "
                               f"{', '.join(names)}")

    flags = {}
    if not flags_required:
        return Frame(title, magic, size, fields, flags)
    for row in _table(source, doc_sections, title, FLAG_COLUMNS, "flag bits"):
        if len(row) != len(FLAG_COLUMNS):
            raise ProtocolDocError(f"{where}: flag row {' | '.join(row)}: not "
                                   f"{len(FLAG_COLUMNS)} cells")
        bit, value, name, _ = row
        if not name:
            continue  # the reserved bits ("2..31")
        if not bit.isdigit() or not value.isdigit() or int(value) != 1 << int(bit):
            raise ProtocolDocError(f"{where}: flag {name}: value {value!r} is not bit {bit!r}")
        flags[name] = int(value)
    if not flags:
        raise ProtocolDocError(f"{where}: no flag bits")
    return Frame(title, magic, size, fields, flags)


def load(text, source=paths.PROTOCOL_MD):
    """(command Frame, status Frame, path Frame, frame size) from the text of PROTOCOL.md."""
    doc = sections(text)
    transport = doc.get(TRANSPORT_SECTION, "")
    m = re.search(r"exactly \*\*(\d+) bytes\*\*", transport)
    if not m:
        raise ProtocolDocError(f"{source}: section '{TRANSPORT_SECTION}' states no frame size "
                               "('exactly **N bytes**')")
    size = int(m.group(1))
    command = _frame(source, doc, COMMAND_TABLE, size)
    status = _frame(source, doc, STATUS_TABLE, size)
    path = _frame(source, doc, PATH_TABLE, size, flags_required=False)
    if len({command.magic, status.magic, path.magic}) != 3:
        raise ProtocolDocError(f"{source}: two of the command, status and path frames have the "
                               "same magic")
    return command, status, path, size


def _load_document():
    try:
        with open(paths.PROTOCOL_MD, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise ProtocolDocError(f"{paths.PROTOCOL_MD}: {e.strerror}; the protocol's layout is read "
                               "from it") from None
    return load(text)


COMMAND, STATUS, PATH, FRAME_SIZE = _load_document()
