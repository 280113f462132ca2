# Dynamic test on the paper's object at 100 mm/s with the fast timing (the RAPID socket module at
# its shortest move time, 20 ms; about 50 ms from command to motion): the same controller with
# its gains scaled to the cycle keeps contact and range, and the motion priority slows the robot
# much less than at 150 ms.
surface:
  type: sine                 # the paper's test object: 500 x 70 mm, 20 mm peak-to-peak,
  length_mm: 500             # one wave along it (src/cell/README.md: why not two)
  width_mm: 70
  amplitude_mm: 10
  wavelength_mm: 500
operator:
  type: programmed
  direction_deg: 0           # along the object (tool +x)
mode: programmed
preset: fast
speed_mm_s: 100
duration_s: 30
seed: 1
