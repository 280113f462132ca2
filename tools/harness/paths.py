"""Where the repository's files are, from this package's own place (tools/harness/)."""
import os

TOOLS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(TOOLS)
CONFIG = os.path.join(REPO, "config")
# The configuration a real cell installs; the cell's daemon runs it with the cell's overlays.
SHIPPED_CONFIG = os.path.join(CONFIG, "contourd.yaml")
CELL_PRESETS = os.path.join(REPO, "src", "cell", "presets")
SCENARIOS = os.path.join(TOOLS, "scenarios")
RUN_SCENARIO = os.path.join(TOOLS, "run-scenario")
PROTOCOL_MD = os.path.join(REPO, "rapid", "PROTOCOL.md")
DEFAULT_BUILD = os.path.join(REPO, "build")


def cell_overlay(name):
    """src/cell/presets/NAME.contourd.yaml: the daemon's overlay for the cell (cell) or a preset."""
    return os.path.join(CELL_PRESETS, name + ".contourd.yaml")


def scenario(name):
    """tools/scenarios/NAME.yaml."""
    return os.path.join(SCENARIOS, name + ".yaml")
