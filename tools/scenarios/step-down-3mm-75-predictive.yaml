# A 3 mm step down across the path at x = 250 mm: the plate drops off an edge, mid traverse.
# Asserted against the paper's law (tests/cell/predictive_surfaces_test.py).
surface:
  type: profile
  width_mm: 70
  points_mm: [[0, 0], [250, 0], [251, -3], [500, -3]]
operator:
  type: programmed
  direction_deg: 0           # along the object (tool +x)
mode: programmed
preset: paper
speed_mm_s: 75
duration_s: 60
seed: 1
daemon_set:
  control.prediction.enabled: true
