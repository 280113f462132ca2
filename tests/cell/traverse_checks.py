"""What "kept" means for a traverse of the virtual cell, asserted from its summary.json: shared by
the paper's experiments and the predictive mode's."""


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
