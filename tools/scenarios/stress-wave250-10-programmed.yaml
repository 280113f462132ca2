# The two-wave object (stress-wave250-75-programmed.yaml) at a crawl: a set 10 mm/s with the
# paper's law, nearly a static follow of the surface. What it shows is the tool on this surface,
# not a controller's lag: at each crest (0.36 deg of normal turn per mm) the 40 mm plate stands
# off the normal under its centre, beyond the 2 deg of the flat criterion, even this slowly (the
# `max plate` column). The `flat` share of a run on this object then says how much of its time
# the tool spends on the crests, not how well it follows them.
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
speed_mm_s: 10
duration_s: 200
seed: 1
