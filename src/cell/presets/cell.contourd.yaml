# The daemon in the virtual cell: an overlay on config/contourd.yaml, the file a real cell
# installs (it documents every key). Only what differs in the cell is here; each timing adds its
# own overlay on top (<preset>.contourd.yaml beside this file), a scenario its `daemon_set`, and
# tools/run-scenario the run's ports and paths last. `contourd --print-config config/contourd.yaml
# --overlay THIS --overlay paper.contourd.yaml` shows the result, each value with its file.
#
# The cell's PC and hardware: the robot is the cell's controller on 127.0.0.1 and its status
# frames are the sync; the potentiometers are the cell's IIO sysfs tree (contour-cell
# --print-calibration); the stick is a script; no page, no lock, no real-time scheduling (the
# cell runs beside the daemon on one machine).
robot:
  host: 127.0.0.1
sync:
  source: robot              # each status frame (EGM: each EgmRobot) is the sync
joystick:
  source: script
  invert_y: false
  script: [[0, 0, 0, false]]
sensors:
  sysfs_root: /tmp/contour-cell/sysfs  # contour-cell --sysfs-dir
  device: contour-cell-adc
  dz_range_mm: 9.0           # beyond the 8 mm stroke (presets/tool.yaml): the reading cannot be right
  theta_range_deg: 13.0      # beyond the 12 deg joint range
  channels:
    dz:
      calibration: [[450, -8], [2850, 8]]
    theta_x:
      calibration: [[450, -12], [2850, 12]]
    theta_y:
      calibration: [[2850, -12], [450, 12]]  # this potentiometer is wired reversed
hmi:
  listen: ""                 # no page in scenario runs (tools/demo --live turns it on)
service:
  lock_file: ""              # scenario runs: tools/run-scenario sets one in the run's directory
realtime:
  sched_fifo: false
  lock_memory: false
  cpu_dma_latency_us: -1     # leave the machine's idle states alone

# The paper's law as the cell's experiments were tuned with it: three P sub-controllers. The robot
# executes a command about five cycles after it is sent (paper timing): gains well below the
# stability limit of an integrator behind that delay (about 0.3 per cycle). P 0.1 gives the static
# step test 4.5 % overshoot and no secondary overshoot (0.15: 22 %). The timing overlays scale
# what depends on the cycle.
control:
  dz:
    P: 0.1
    I: 0.0
    derivative_filter_s: 0.0
    integral_limit_mm: 0.0
    output_limit_mm: 5.0
  theta_x:
    P: 0.1
    I: 0.0
    derivative_filter_s: 0.0
    integral_limit_deg: 0.0
    output_limit_deg: 3.0
  theta_y:
    P: 0.1
    I: 0.0
    derivative_filter_s: 0.0
    integral_limit_deg: 0.0
    output_limit_deg: 3.0
  # The predictive mode, off unless a scenario turns it on (control.prediction.enabled), with the
  # horizon as tuned on the paper's object and the two-wave object (the servo lag is each
  # timing's): a faster growth takes the plate to its joint limit on the two-wave crests, a
  # slower one keeps the paper's object at 100 mm/s below the predictive mode's goal
  # (tests/cell/predictive_experiments_test.py).
  prediction:
    horizon_growth_mm_s: 13.0
    max_turn_deg: 9.0
motion:
  mode: programmed
  dz_max_mm: 3.0             # tangential motion stops well before the 8 mm end of stroke ...
  theta_x_max_deg: 5.0       # ... and the 12 deg joint limits (800 ms of lag to cover)
  theta_y_max_deg: 5.0
