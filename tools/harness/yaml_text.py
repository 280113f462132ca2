"""The project's YAML files (block-style maps, two-space indentation, one `key: value` per line)
read and edited as text, without a YAML library (Debian's python3 has none): a value is found by
its dotted key path and replaced on its own line; every other line, comments included, is kept
as it is."""
import re

KEY_LINE = re.compile(r"^(?P<indent> *)(?P<key>[A-Za-z_][A-Za-z0-9_]*):(?P<rest>.*)$")


class MissingKey(KeyError):
    """A dotted key that is not in the text; the message names it and the file."""


def find_key(lines, path):
    """Index of the line holding dotted `path` (block maps, two-space indentation), or None."""
    want = path.split(".")
    stack = []  # (indent, key) of the maps we are in
    for i, line in enumerate(lines):
        m = KEY_LINE.match(line)
        if not m:
            continue
        indent = len(m.group("indent"))
        while stack and stack[-1][0] >= indent:
            stack.pop()
        keys = [k for _, k in stack] + [m.group("key")]
        if keys == want:
            return i
        stack.append((indent, m.group("key")))
    return None


def get_value(lines, path):
    """The scalar value (comment stripped) of dotted `path`, or None when there is no such key."""
    i = find_key(lines, path)
    if i is None:
        return None
    rest = KEY_LINE.match(lines[i]).group("rest")
    return rest.split("#", 1)[0].strip()


def scalar(text, path, source="<text>"):
    """The scalar value (comment stripped) of one dotted key of `text`; MissingKey without it."""
    value = get_value(text.splitlines(), path)
    if value is None:
        raise MissingKey(f"{source}: no key {path}")
    return value


def set_value(lines, path, value, source="<text>", note=None):
    """Replaces the value of dotted `path` in `lines` (a list, changed in place). The line's own
    comment goes; `note`, when given, becomes its comment. MissingKey without the key."""
    i = find_key(lines, path)
    if i is None:
        raise MissingKey(f"{source}: no key {path} to set")
    m = KEY_LINE.match(lines[i])
    lines[i] = f"{m.group('indent')}{m.group('key')}: {value}" + (f"  # {note}" if note else "")


def override(text, values, source="<text>"):
    """Returns `text` with the scalar value of each dotted key in `values` replaced (comments on
    those lines dropped), ending with one newline. Keys that are not in the text are an error
    naming them all and the file."""
    lines = text.splitlines()
    missing = sorted(path for path in values if find_key(lines, path) is None)
    if missing:
        raise MissingKey(f"{source}: no key {', '.join(missing)} to set")
    for path, value in values.items():
        set_value(lines, path, value, source)
    return "\n".join(lines) + "\n"


def without_block(text, key):
    """`text` without the top-level `key` and the lines indented under it."""
    out, skipping = [], False
    for line in text.splitlines():
        m = KEY_LINE.match(line)
        if m and not m.group("indent"):
            skipping = m.group("key") == key
        elif line and not line.startswith((" ", "#")):
            skipping = False
        if not skipping:
            out.append(line)
    return "\n".join(out) + "\n"


def overlay(values):
    """Dotted keys and their values (YAML text, or numbers) as the block-style map an overlay file
    holds: {"robot.port": 11020, "robot.host": "127.0.0.1"} -> "robot:\\n  port: 11020\\n  host: ..."."""
    tree = {}
    for path, value in values.items():
        node = tree
        *parents, key = path.split(".")
        for p in parents:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise ValueError(f"{path}: {p} holds a value, not a map")
        node[key] = value
    lines = []

    def emit(node, depth):
        for key, value in node.items():
            if isinstance(value, dict):
                lines.append(f"{'  ' * depth}{key}:")
                emit(value, depth + 1)
            else:
                lines.append(f"{'  ' * depth}{key}: {value}")

    emit(tree, 0)
    return "\n".join(lines) + "\n"


def flow_script(script):
    """A joystick script [(t_s, jx, jy, enable), ...] as a one-line YAML flow sequence."""
    rows = ", ".join(
        f"[{t:g}, {jx:g}, {jy:g}, {'true' if enable else 'false'}]" for t, jx, jy, enable in script
    )
    return f"[{rows}]"
