# A harder object than the paper's dynamic test: two waves (250 mm) on the 500 mm object, so the
# surface normal turns 0.36 deg per mm at the crests. Behind the paper's 800 ms lag the motion
# priority must nearly stop the tool at every crest; with a simple P controller the joints reach
# their limits there and at the second crest the shaft bottoms out (src/cell/README.md). In the
# demo beside the predictive mode (stress-wave250-75-predictive.yaml).
surface:
  type: sine                 # 500 x 70 mm, 20 mm peak-to-peak (the paper's object),
  length_mm: 500             # two waves along it
  width_mm: 70
  amplitude_mm: 10
  wavelength_mm: 250
operator:
  type: programmed
  direction_deg: 0           # along the object (tool +x)
mode: programmed
preset: paper
speed_mm_s: 75
duration_s: 30
seed: 1
