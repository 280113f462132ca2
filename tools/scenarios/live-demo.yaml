# tools/demo --live: a run to watch on the operator's page, in real time. The paper's object
# crawled in programmed mode (the stick stays in neutral, so a fault reset from the page is
# taken) with the shipped configuration (the predictive mode), for two minutes.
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
speed_mm_s: 4
duration_s: 120
seed: 5
daemon_set:
  control.prediction.enabled: true
planned_end: duration
