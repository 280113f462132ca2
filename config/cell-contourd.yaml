# contourd configuration for the virtual cell (contour-cell, src/cell/README.md): the predictive
# mode on (issue 14; README, "Beyond the paper: the predictive mode"). Otherwise exactly
# config/cell-contourd-paper.yaml, which reproduces the paper with prediction off. The same keys
# as config/contourd.yaml, which documents every one; only the values differ. The robot is the
# cell's controller on 127.0.0.1, the sync is its status and path frames, the sensors are the
# cell's IIO sysfs tree, and the joystick is a script (tools/run-scenario rewrites
# sensors.sysfs_root, robot.port, telemetry.csv_path, the mode, speeds and the joystick script per
# scenario).
#
# Tool (config/cell-tool.yaml): stroke +-8 mm, plate joints +-12 deg; paper timing
# (config/cell-paper.yaml): 150 ms cycle, about 740 ms from the robot taking a command to moving.

cycle:
  period_s: 0.150            # = robot.cycle_s of the paper preset
  sync_delay_s: 0.010        # = lockstep.sensor_read_s of the paper preset
  overrun_fault_streak: 5

# The robot executes a command about five cycles after it is sent: gains well below the
# stability limit of an integrator behind that delay (about 0.3 per cycle). P 0.1 gives the
# static step test 4.5 % overshoot and no secondary overshoot (0.15: 22 %).
control:
  # The predictive mode (README, "Beyond the paper: the predictive mode"). Its corrections come
  # from the surface it fits ahead; the PIDs below are its fallback (and the paper's law).
  prediction:
    enabled: true
    lag_source: robot       # measured from the module's path frames (protocol v1.1) ...
    servo_lag_s: 0.08       # ... plus the paper preset's servo time constant (cell-*.yaml)
    gain: 0.5
    window_mm: 80.0
    window_min_mm: 20.0
    max_samples: 16
    cubic_span_mm: 0.0
    horizon_start_mm: 50.0
    horizon_min_mm: 10.0
    horizon_max_mm: 150.0
    horizon_growth_mm_s: 14.0
    max_turn_deg: 9.0
    measured_free_scale: 1.5
    measured_stop_scale: 2.3
  dz:
    P: 0.1
    I: 0.0
    D: 0.0
    setpoint_mm: 0.0
    derivative_filter_s: 0.0
    integral_limit_mm: 0.0
    output_limit_mm: 5.0
    anti_windup: conditional_integration
    tracking_time_s: 1.0
  theta_x:
    P: 0.1
    I: 0.0
    D: 0.0
    setpoint_deg: 0.0
    derivative_filter_s: 0.0
    integral_limit_deg: 0.0
    output_limit_deg: 3.0
    anti_windup: conditional_integration
    tracking_time_s: 1.0
  theta_y:
    P: 0.1
    I: 0.0
    D: 0.0
    setpoint_deg: 0.0
    derivative_filter_s: 0.0
    integral_limit_deg: 0.0
    output_limit_deg: 3.0
    anti_windup: conditional_integration
    tracking_time_s: 1.0

motion:
  mode: programmed
  v_max_mm_s: 100.0
  dz_max_mm: 3.0             # tangential motion stops well before the 8 mm end of stroke ...
  theta_x_max_deg: 5.0       # ... and the 12 deg joint limits (800 ms of lag to cover)
  theta_y_max_deg: 5.0
  joystick_deadzone: 0.05
  traded:
    take_over_below: 0.3
    hand_back_above: 0.7
  programmed:
    direction_deg: 0.0       # along the object (tool +x)
    speed_mm_s: 75.0

joystick:
  source: script
  device: 0
  axis_x: 0
  axis_y: 1
  invert_x: false
  invert_y: false
  enable_button: 0
  reset_button: 1
  script: [[0, 0, 0, false]]

sensors:
  sysfs_root: /tmp/contour-cell/sysfs  # contour-cell --sysfs-dir
  device: contour-cell-adc
  stuck_after_s: 2.0
  dz_range_mm: 9.0           # beyond the 8 mm stroke: the reading cannot be right
  theta_range_deg: 13.0      # beyond the 12 deg joint range
  # contour-cell --print-calibration
  channels:
    dz:
      index: 0
      calibration: [[450, -8], [2850, 8]]
      min_mV: 0.0
      max_mV: 3300.0
    theta_x:
      index: 1
      calibration: [[450, -12], [2850, 12]]
      min_mV: 0.0
      max_mV: 3300.0
    theta_y:
      index: 2
      calibration: [[2850, -12], [450, 12]]  # this potentiometer is wired reversed
      min_mV: 0.0
      max_mV: 3300.0

robot:
  host: 127.0.0.1
  port: 11020                # contour-cell --port
  connect_timeout_s: 1.0
  reconnect_backoff_max_s: 2.0
  io_timeout_s: 0.002
  max_commands_behind: 3

sync:
  source: robot              # each status frame is the sync
  timeout_s: 0.5
  gpio:
    chip: gpiochip0
    line: 0
    min_interval_s: 0.0

telemetry:
  csv_path: contourd.csv
  queue_capacity: 4096
  log_level: info

hmi:
  listen: ""                 # no page in scenario runs (tools/demo --live turns it on)
  token_file: ""

service:
  lock_file: ""              # scenario runs: tools/harness sets one in the run's directory

safety:
  max_step_mm: 20.0          # the module's MAX_STEP_MM (rapid/ContourServer.mod)
  max_rotation_step_deg: 3.0 # its MAX_ROTATION_STEP_DEG; both at once 4.2 deg in 150 ms, within
                             # its MAX_ROTATION_SPEED_DEG_S (60 deg/s = 9 deg per 150 ms)
  workspace_x_mm: [-1000.0, 1000.0]
  workspace_y_mm: [-1000.0, 1000.0]
  workspace_z_mm: [-300.0, 300.0]

realtime:
  sched_fifo: false          # the virtual cell runs beside the daemon on one machine
  priority: 80
  lock_memory: false
  cpu: -1
