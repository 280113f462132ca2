# Dynamic test on the paper's object at 100 mm/s with the egm preset: the IRC5 running
# rapid/ContourEGM.mod (Externally Guided Motion, an EgmRobot every 4 ms, about 58 ms from a
# reference to motion), contourd with robot.interface: egm and its gains scaled to the 4 ms cycle.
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
preset: egm
speed_mm_s: 100
duration_s: 30
seed: 1
