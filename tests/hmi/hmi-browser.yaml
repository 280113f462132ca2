# The browser test's run (tests/hmi/browser_test.py): the paper's object crawled in programmed
# mode (the stick stays in neutral, so a fault reset is taken), paper timing, in real time; long
# enough for the test, which stops it when done.
surface:
  type: sine
  length_mm: 500
  width_mm: 70
  amplitude_mm: 10
  wavelength_mm: 500
operator:
  type: programmed
  direction_deg: 0
mode: programmed
preset: paper
speed_mm_s: 5
duration_s: 180
seed: 3
planned_end: duration
