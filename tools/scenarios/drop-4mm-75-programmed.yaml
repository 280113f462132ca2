# A 4 mm drop across the path: the plate lands on the lower level with
# a contact force spike of a millisecond far above the motion supervision's limit, while the
# shaft is mid-stroke. The robot feels only the shaft, so the traverse goes on to the far end.
surface:
  type: profile
  width_mm: 70
  points_mm: [[0, 0], [250, 0], [251, -4], [500, -4]]
operator:
  type: programmed
  direction_deg: 0           # along the profile (tool +x)
mode: programmed
preset: paper
speed_mm_s: 75
duration_s: 40
seed: 1
