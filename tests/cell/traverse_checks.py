"""What "kept" means for a traverse of the virtual cell, asserted from its summary.json, and the
seeds a goal must hold for: shared by the paper's experiments and the predictive mode's."""
import os

from harness import paths, scenario as scenarios

# The cell's move-time variation (src/cell/README.md) follows the scenario's seed: a goal holds for
# each of these, not for one lucky draw.
SEEDS = (1, 2, 3, 4, 5)


def scenario_path(name, seed, work):
    """tools/scenarios/NAME.yaml, or for a seed other than its own a copy with that seed in WORK."""
    path = paths.scenario(name)
    if seed is None:
        return path
    return scenarios.with_values(path, {"seed": seed}, os.path.join(work, f"{name}-seed{seed}-in"))


def assert_kept(test, s):
    """The run reached the far end with the plate in contact, in range and flat at every 1 ms
    physics step (cell-result.json, not only the sampled rows), and no fault."""
    test.assertTrue(s["completed"], f"the traverse ended with {s['end']}: {s['end_text']}")
    test.assertEqual(s["end"], "far_end")
    test.assertEqual(s["contact_fraction"], 1.0, "the plate stays in contact")
    test.assertEqual(s["within_range_fraction"], 1.0, "extension and angles stay in range")
    test.assertEqual(s["flat_fraction"], 1.0,
                     f"the plate stays within 2 deg of the surface normal "
                     f"(max {s['max_plate_angle_deg']} deg)")
    test.assertEqual(s["faults"], 0)
