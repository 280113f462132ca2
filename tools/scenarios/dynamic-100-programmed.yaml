# Dynamic test on the paper's object (paper 5.2): a straight path along the object at 100 mm/s
# with the paper's timing. Compensation on: the plate must stay in contact and within its range
# for the whole traverse (the run ends when the plate reaches the far end of the object).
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
preset: paper
speed_mm_s: 100
duration_s: 30
seed: 1
