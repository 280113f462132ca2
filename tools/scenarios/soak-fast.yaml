# Soak run (tests/soak): the paper's object at a crawl with the fast timing (the RAPID
# socket module at 20 ms), long enough for 20,000 cycles while faults are injected between daemon
# and cell.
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
preset: fast
speed_mm_s: 1
duration_s: 420
seed: 7
planned_end: duration         # a 420 s soak: it is not meant to reach the far end
