# contourd configuration: the default for a real cell (ABB IRB2400, 3-DOF compliant tool on a
# USB ADC, joystick over SDL, robot sync pulse on a GPIO line).
#
# Check a file without starting anything:  contourd --check-config FILE
#
# Layers: this file can stay as installed while another one changes a few keys on top of it:
#   contourd --config FILE --overlay SITE.yaml --set control.dz.P=0.2
# applies SITE.yaml's keys, then the setting, over FILE's (maps merge key by key, any other value
# is replaced whole, the last layer wins; SIGHUP reads every layer again). Errors name the layer
# a key came from. contourd --print-config FILE [--overlay ...] [--set ...] prints the result,
# each value with the file and line (or setting) it came from. The virtual cell runs this file
# with its overlays (src/cell/presets/*.contourd.yaml).
#
# Rules for every key:
# - Units are in the key names: _s seconds, _mm millimetres, _deg degrees, _mm_s mm per second,
#   _mV millivolts.
# - Keys marked REQUIRED must be present. Every other key may be left out; it then takes the
#   default written in its comment ("default: ...").
# - Ranges are inclusive unless written "more than" / "less than". A value outside its range, a
#   wrong type, .nan/.inf, an unknown key (a typo such as Kp for P) or a key given twice rejects
#   the whole file with file:line:column and the key path; nothing starts.
# - SIGHUP (systemctl reload contourd) reloads control.* and motion.* at a cycle boundary; a new
#   motion.mode takes effect through `ready` (the robot holds until the stick is seen in neutral).
#   Changes to any other section are named in a warning and take effect on restart. An invalid
#   file keeps the running settings.

cycle:
  period_s: 0.150            # REQUIRED. Control cycle period, s; 0.001 to 1. The paper uses
                             # 150 ms (the time-specified robot move varies by up to 40 ms).
  sync_delay_s: 0.010        # Wait after each sync before reading the sensors, s; 0 or more and
                             # less than period_s. Keeps the sensing-to-motion lag constant.
                             # default: 0.01
  overrun_fault_streak: 5    # This many consecutive overrun cycles latch a fault; 1 to 100000.
                             # default: 5

# Three independent incremental PID sub-controllers (paper 3.3): m = P*e + I*int(e dt) + D*de/dt,
# where e = measurement - set point (mm for dz, deg for the angles) and m is the correction
# *per cycle* in the same unit. The robot lags several cycles behind, so keep P well below 1.
# Per axis: P, I, D are REQUIRED, finite and 0 or more (units: P [U/cycle per U],
# I [U/cycle per U*s], D [U/cycle per U/s]); output_limit is REQUIRED as well.
# The gains below are the ones the virtual cell holds to the paper's criteria with this file
# (README.md, "The paper's experiments"; tests/cell/experiments_test.py): the static steps of
# every axis (paper 5.1) overshoot less than 5 % with no secondary overshoot, and the paper's
# object is traversed at 75 and 100 mm/s (paper 5.2) with contact and range kept. The robot's
# lag (800 ms, paper 5.3) is what limits them: with P 0.25 and I 0.02 the cell's dz step
# overshoots into a collision. Retune on a real cell with the static test (test_signal below)
# before any traverse.
control:
  dz:
    P: 0.1
    I: 0.0
    D: 0.0
    setpoint_mm: 0.0             # Extension to hold, mm from mid stroke; |value| less than
                                 # sensors.dz_range_mm. default: 0
    derivative_filter_s: 0.0     # First-order filter time constant on de/dt (derivative on the
                                 # measurement), s; 0 or more, 0 = unfiltered. default: 0
    integral_limit_mm: 0.0       # Bound on |I term|, mm per cycle; 0 or more, and more than 0
                                 # whenever I is more than 0. default: 0
    output_limit_mm: 5.0         # REQUIRED. Bound on |correction|, mm per cycle; more than 0.
    anti_windup: conditional_integration  # none | conditional_integration | back_calculation.
                                 # default: conditional_integration
    tracking_time_s: 1.0         # Back-calculation time constant, s; more than 0. default: 1
  theta_x:
    P: 0.1
    I: 0.0
    D: 0.0
    setpoint_deg: 0.0            # Plate angle to hold, deg; |value| less than
                                 # sensors.theta_range_deg. default: 0
    derivative_filter_s: 0.0     # As for dz, s. default: 0
    integral_limit_deg: 0.0      # Bound on |I term|, deg per cycle; 0 or more. default: 0
    output_limit_deg: 3.0        # REQUIRED. Bound on |correction|, deg per cycle; more than 0.
    anti_windup: conditional_integration  # As for dz. default: conditional_integration
    tracking_time_s: 1.0         # As for dz, s. default: 1
  theta_y:
    P: 0.1
    I: 0.0
    D: 0.0
    setpoint_deg: 0.0            # As for theta_x. default: 0
    derivative_filter_s: 0.0     # s. default: 0
    integral_limit_deg: 0.0      # deg per cycle. default: 0
    output_limit_deg: 3.0        # REQUIRED. deg per cycle; more than 0.
    anti_windup: conditional_integration  # default: conditional_integration
    tracking_time_s: 1.0         # s. default: 1
  # The predictive mode (src/control/README.md): the corrections come
  # from the surface fitted ahead of the tool, where this cycle's command will execute; the PIDs
  # above stay the fallback whenever that prediction cannot be trusted (its reason is the CSV's
  # `prediction` column). Needs robot.interface: socket.
  prediction:
    enabled: false               # default: false (the paper's law)
    lag_source: robot            # robot | configured. The lag from the robot taking a command
                                 # (its status frame) to the readings showing it. robot: measured
                                 # from the robot's path frames (protocol v1.1: where its path
                                 # planner is), plus servo_lag_s; until the first is located on
                                 # the path (from a v1 module: never) the law is the paper's and
                                 # the telemetry says lag_unmeasured. configured: lag_s.
                                 # default: robot
    lag_s: 0.75                  # lag_source configured only: the whole lag, s; 0 to 5.
                                 # default: 0.75
    servo_lag_s: 0.0             # lag_source robot only: what the servos lag behind the planned
                                 # path the robot reports (no RAPID function reports it), s; 0 to
                                 # 1. A reading is placed where the planner stood this long
                                 # before it. default: 0
    gain: 0.5                    # Of the error the commands in flight leave, corrected each
                                 # cycle (the step's own change is corrected whole); more than 0,
                                 # up to 1. default: 0.5
    window_mm: 80.0              # The surface is fitted over at most this much of the path
                                 # behind the tool, mm; 5 to 1000. default: 80
    window_min_mm: 20.0          # ... and at least this much (it fits about as much as it
                                 # predicts ahead), mm; 5 to window_mm. default: 20
    max_samples: 16              # ... over at most this many of the newest contacts; 1 to 64.
                                 # default: 16
    cubic_span_mm: 30.0          # A cubic profile once the contacts span this much, mm; 0 =
                                 # quadratic always. default: 0
    horizon_start_mm: 72.0       # The blind horizon (how far beyond the newest contact a
                                 # command may execute) after a reset, mm. It grows only once the
                                 # surface has turned: a flat lead-in is no licence. default: 50
    horizon_min_mm: 10.0         # Its least, mm; more than 0. default: 10
    horizon_max_mm: 150.0        # Its most, mm; more than horizon_min_mm. default: 150
    horizon_growth_mm_s: 13.0    # Its growth while the measured errors stay free, mm/s; 0 or
                                 # more. default: 10
    max_turn_deg: 9.0            # The normal may turn at most this much over it, at the turn
                                 # rate at the newest contact or the sharpest seen lately, deg;
                                 # more than 0, at most (1 - end_stop_margin) x
                                 # tool_joint_range_deg. default: 10
    max_change_error_deg: 6.0    # ... and a turn rate changing as fast as the fastest change seen
                                 # lately may leave the extrapolated normal at most this far off
                                 # over the distance in flight, deg; the same bounds. default: 6
    measured_free_scale: 1.2     # Measured errors up to this many times motion.*_max do not
                                 # slow the tool; 0 to 10, less than measured_stop_scale.
                                 # default: 1.5
    measured_stop_scale: 2.0     # At this many times motion.*_max it stands still; 0 to 10.
                                 # default: 2.3
    tool_stroke_mm: 8.0          # The compliant tool's end stops: the shaft travels this far
                                 # either side of mid stroke, mm; more than 0, up to 100.
                                 # default: 8
    tool_joint_range_deg: 12.0   # ... each plate joint this far either side of square, deg; more
                                 # than 0, up to 90. default: 12
    end_stop_margin: 0.15        # A reading within this share of a range from its end stop is
                                 # no surface sample: the paper's law takes over at once, for one
                                 # lag after the last such reading; 0 to 0.5. default: 0.15

motion:
  mode: shared               # REQUIRED. shared | traded | programmed | manual (paper 3.1).
                             # shared: operator steers, computer compensates; traded: the computer
                             # takes tangential authority when s falls low; programmed: fixed
                             # direction and speed below; manual: no compensation (setting up).
  v_max_mm_s: 100.0          # REQUIRED. Surface speed at full joystick deflection, mm/s; more
                             # than 0, up to 250 (the hard safety cap).
  dz_max_mm: 3.0             # |dz error| at which tangential motion stops (s = 0), mm; more
                             # than 0. Well inside the stroke: with 800 ms of lag to cover, the
                             # tool must stop before the end stops (the traverses above).
                             # default: 10
  theta_x_max_deg: 5.0       # |theta_x error| at which s = 0, deg; more than 0, up to 90.
                             # default: 20
  theta_y_max_deg: 5.0       # |theta_y error| at which s = 0, deg; more than 0, up to 90.
                             # default: 20
  joystick_deadzone: 0.05    # Normalised deflection counted as zero; 0 up to but not including 1.
                             # default: 0.05
  traded:
    take_over_below: 0.3     # Traded mode: the computer takes authority when s falls below
                             # this; 0 to 1, less than hand_back_above. default: 0.3
    hand_back_above: 0.7     # ... and hands it back once s rises above this (hysteresis); 0 to 1.
                             # default: 0.7
  programmed:
    direction_deg: 0.0       # Programmed mode: direction in the plate plane from tool +x, deg;
                             # -360 to 360. default: 0
    speed_mm_s: 75.0         # Programmed mode: surface speed, mm/s; more than 0, at most
                             # v_max_mm_s. default: 75

joystick:
  source: sdl                # sdl (a real joystick) | script (plays `script` through an SDL
                             # virtual joystick inside the daemon). default: sdl
  device: 0                  # SDL joystick: index (0, 1, ...) or a substring of its name.
                             # default: 0
  axis_x: 0                  # SDL axis for tangential x; 0 to 255. default: 0
  axis_y: 1                  # SDL axis for tangential y; 0 to 255, not axis_x. default: 1
  invert_x: false            # true | false. default: false
  invert_y: true             # true | false; most sticks report forward as negative. default: true
  enable_button: 0           # Dead-man button, held for motion; 0 to 255. default: 0
  reset_button: 1            # Clears a latched fault (stick in neutral); 0 to 255, not
                             # enable_button. default: 1
  script: []                 # Only for source: script, and then REQUIRED and not empty:
                             # [[t_s, jx, jy, enable], ...] with t_s in s (0 or more, strictly
                             # increasing), jx, jy deflections -1 to 1, enable true/false or 1/0.
                             # Example: [[0, 0, 0, false], [1.0, 0, 0, true], [2.0, 0.5, 0, true]]
                             # t_s is on the run's clock: with sync.source: robot the robot's
                             # own (status frames), else the sync time; 0 is the first cycle.
                             # default: []

sensors:
  sysfs_root: /sys/bus/iio/devices  # Directory holding the IIO devices (iio:deviceN).
                             # default: /sys/bus/iio/devices
  device: 0                  # IIO device: the content of its `name` file, or the index N of
                             # iio:deviceN. default: 0
  file_access: auto          # How each cycle reads the raw values: pread (files opened once,
                             # read in place: what sysfs does), reopen (open/read/close each
                             # time: a tree whose files are replaced by rename, as the virtual
                             # cell's), auto (pread on sysfs, reopen elsewhere); auto | pread |
                             # reopen. default: auto
  stuck_after_s: 2.0         # A raw reading unchanged for this long while moving is a fault
                             # (stuck potentiometer), s; more than 0. default: 2
  dz_range_mm: 12.0          # |dz| beyond this is a fault (lost contact / end of stroke), mm;
                             # more than 0. default: 12
  theta_range_deg: 25.0      # |theta_x| or |theta_y| beyond this is a fault, deg; more than 0,
                             # up to 90. default: 25
  # One entry per potentiometer; each needs its own index. Reading: mV = (raw + offset) * scale
  # from the device's sysfs files, then the two-point line through `calibration` gives the value.
  channels:
    dz:
      index: 0                     # REQUIRED. K of in_voltageK_raw; 0 to 2147483647.
      calibration: [[0, -15], [3300, 15]]  # REQUIRED. Two points [mV, mm] with different mV
                                   # and different values (12-bit ADC at 0..3300 mV).
      min_mV: 0.0                  # Readings below this are a fault (broken wire), mV.
                                   # default: 0
      max_mV: 3300.0               # Readings above this are a fault, mV; more than min_mV.
                                   # default: 3300
    theta_x:
      index: 1                     # REQUIRED. 0 to 2147483647.
      calibration: [[0, -30], [3300, 30]]  # REQUIRED. Two points [mV, deg].
      min_mV: 0.0                  # mV. default: 0
      max_mV: 3300.0               # mV. default: 3300
    theta_y:
      index: 2                     # REQUIRED. 0 to 2147483647.
      calibration: [[0, -30], [3300, 30]]  # REQUIRED. Two points [mV, deg].
      min_mV: 0.0                  # mV. default: 0
      max_mV: 3300.0               # mV. default: 3300

robot:
  host: 192.168.125.1        # REQUIRED. Address of the robot controller (the RAPID TCP server).
  port: 11020                # TCP port; 1 to 65535. default: 11020
  connect_timeout_s: 1.0     # Give up one connection attempt after this, s; more than 0, up to
                             # 60. default: 1
  reconnect_backoff_max_s: 2.0  # Longest wait between reconnection attempts, s; more than 0,
                             # up to 60. default: 2
  io_timeout_s: 0.002        # Sends never block the cycle; the robot refusing our bytes for
                             # longer than this means a stalled peer and closes the link, s;
                             # more than 0, up to 60. default: 0.002
  max_commands_behind: 3     # The robot falling further behind than this many commands is a
                             # fault (socket interface); 1 to 100. default: 3
  interface: socket          # socket (rapid/ContourServer.mod over TCP: port, timeouts above) |
                             # egm (ABB Externally Guided Motion over UDP, rapid/ContourEGM.mod:
                             # the egm keys below; with sync.source robot each EgmRobot message
                             # is the sync). default: socket
  egm:
    port: 6510               # UDP port contourd listens on: the UdpUc device's remote port in
                             # the controller's SIO.cfg; 1 to 65535. default: 6510
    listen_address: ""       # The local address it listens on: "" = the one the PC reaches
                             # robot.host through (the robot's network only), or a numeric
                             # address (0.0.0.0 or :: for every interface). EGM has no
                             # authentication: give the robot a network of its own
                             # (rapid/README.md, "ContourEGM"). default: ""
    timeout_s: 0.1           # No EgmRobot from robot.host for this long ends the session (a
                             # link_down fault while running), s; more than 0, up to 60.
                             # default: 0.1
    max_seqno_gap: 5         # An EgmRobot whose seqno jumps by more than this (more than 4
                             # messages lost) is a messages_lost fault while running; every
                             # gap is counted; 1 to 1000. default: 5
    max_tracking_error_mm: 50  # The measured TCP further than this from the reference contourd
                             # sent is a tracking_lost fault while running, mm; more than 0, up
                             # to 1000. default: 50

sync:
  source: gpio               # REQUIRED. gpio (the module's 10 ms pulse on a GPIO line) | robot
                             # (each status frame is the sync) | timer (free-running, bench work).
  timeout_s: 1.0             # No sync for this long is a fault, s; more than cycle.period_s, up
                             # to 60. A lowered speed override slows the robot's cycle with its
                             # moves: at 25 % the module's syncs come 4 x cycle.period_s apart
                             # (plus up to 4 x 40 ms), and a healthy link must not fault then.
                             # default: 0.5
  gpio:
    chip: gpiochip0          # GPIO chip: name, /dev/gpiochipN path or number. default: gpiochip0
    line: 0                  # Line offset on the chip; 0 to 65534. default: 0
    min_interval_s: 0.005    # Edges closer than this are a double-edge fault (a bouncing
                             # contact, a glitch), s; more than 0 and less than cycle.period_s.
                             # The module's edges come at least 15 ms apart (while its
                             # look-ahead fills after a connection; SYNC_PULSE_S + SYNC_GAP_S in
                             # rapid/ContourServer.mod): keep it below that. default: 0.005, or
                             # half the period when that is shorter

telemetry:
  csv_path: contourd.csv     # One CSV row per cycle goes here; "" = no CSV. default: contourd.csv
  queue_capacity: 4096       # Records buffered between the cycle and the writer; a full queue
                             # drops and counts; 16 to 1048576. default: 4096
  log_level: info            # trace | debug | info | warn | error. default: info
  rotate_size_mb: 100        # Once the CSV holds this much (1 MB = 1000000 bytes, header
                             # included) it is closed and rotated, logrotate style: X becomes
                             # X.1, X.1 becomes X.2, ..., and a new X starts with the header; a
                             # row is never split. On the logger thread, never on the cycle; a
                             # failed rotation is logged and X started afresh, never left to
                             # grow; a device (/dev/null) is not rotated. MB; more than 0, up to
                             # 1000000 (no "unbounded": the telemetry must not fill the disk).
                             # default: 100
  keep_files: 10             # Rotated files kept besides the current one (X.1 newest ...
                             # X.keep_files oldest); older ones are deleted; 0 = only X, started
                             # afresh at each rotation. The CSVs take at most (keep_files + 1) x
                             # rotate_size_mb (plus a row) on disk. 0 to 10000. default: 10
  rotate_at_start: true      # At start, a non-empty CSV left by the previous run is rotated
                             # (becomes X.1) instead of overwritten; true | false. default: true

hmi:
  listen: 127.0.0.1:8080     # The operator's web page (src/hmi/README.md): ADDRESS:PORT, an IPv4
                             # address, localhost or [IPv6]; port 0 takes any free port (the URL
                             # is logged); "" = no HMI. 0.0.0.0 opens it to the plant network:
                             # in plain HTTP (a warning is logged) only where the integrator
                             # allows it, else with tls below. default: 127.0.0.1:8080
  token_file: ""             # A file holding the token that the page's actions (reset, stop,
                             # reload) require; "" = a read-only page. A regular file readable
                             # by the daemon's user only (0600: the start is refused otherwise),
                             # its first line 16 characters or more; `contourd --make-token FILE`
                             # writes one. default: ""
  allowed_hosts: []          # The names the page answers to (a request's Host header): a list of
                             # host names or addresses; any other gets 403 (a foreign name that
                             # resolves to this PC is DNS rebinding). [] = the listen address,
                             # localhost, 127.0.0.1, ::1, this machine's host name and its
                             # interfaces' addresses. default: []
  tls:                       # HTTPS and WSS for a page on the plant network (TLS 1.2 or newer).
    cert_file: ""            # PEM: the server's certificate, then any intermediates; "" = plain
                             # HTTP. Set together with key_file. default: ""
    key_file: ""             # PEM: its private key, unencrypted; a regular file readable by the
                             # daemon's user only (0600: the start is refused otherwise).
                             # default: ""

safety:
  max_step_mm: 20.0          # Per-cycle translation clamp applied before encoding, mm; more
                             # than 0, up to 100. default: 20
  max_rotation_step_deg: 3.0 # Per-cycle rotation clamp applied before encoding, deg; more than 0,
                             # up to 30. default: 3
  # Box for the accumulated motion from the start pose, in the tool frame at start, mm: [min, max]
  # with min less than max, and containing 0 (the start pose). At its faces the tool holds its
  # position (tangential motion stops), where the RAPID module would stop the program: keep it
  # inside the module's MAX_OFFSET_MM (500 mm from the start on each axis of wobj0). This box is
  # inside for any start orientation (its farthest corner, 487 mm, plus the module's dz range of
  # 12 mm); for an orientation you know, each base axis may take up to 500 mm less 12.
  workspace_x_mm: [-460.0, 460.0]    # default: [-460, 460]
  workspace_y_mm: [-125.0, 125.0]    # default: [-125, 125]
  workspace_z_mm: [-100.0, 100.0]    # default: [-100, 100]
  elapsed_clock: pc_and_robot  # EGM: the clocks the step limits and the speed caps hold in. A
                             # step is in proportion to the time since the last one, so that
                             # extra, duplicated or replayed EgmRobot datagrams cannot move the
                             # reference faster (the socket module runs each step over its move
                             # time: there the robot's speed is bounded per second by itself).
                             # pc_and_robot: the PC's monotonic clock and the robot's own (the
                             # EgmRobot header's tm), whichever allows less; robot: the robot's
                             # alone, only for a simulated robot that runs faster than the wall
                             # clock (tools/run-scenario in lockstep; needs sync.source: robot).
                             # default: pc_and_robot

realtime:
  sched_fifo: true           # Run the cycle thread SCHED_FIFO; true | false. default: true
  priority: 80               # SCHED_FIFO priority; 1 to 99. default: 80
  lock_memory: true          # mlockall and a prefaulted stack; true | false. default: true
  cpu: -1                    # Pin the cycle thread to this CPU; -1 to 1023, -1 = no pinning.
                             # default: -1
  helper_cpus: []            # The CPUs of every other thread (the page, the notifier, the
                             # telemetry writer, the joystick, signals), kept off the cycle's: a
                             # list of CPU numbers 0 to 1023, each once, never realtime.cpu (a
                             # list needs realtime.cpu set); [] = every CPU the process may use
                             # but realtime.cpu (with cpu -1: not restricted). A CPU the machine
                             # lacks is a warning at start. default: []
  cpu_dma_latency_us: 0      # PM QoS: hold /dev/cpu_dma_latency at this many us while running, so
                             # idle CPUs wake fast (0: they poll; costs idle power); -1 to leave
                             # the system's setting alone. -1 to 1000000. default: -1

service:
  lock_file: /run/contourd/contourd.lock  # The single-instance lock: what stops a second daemon
                             # on the same cell (two daemons would command one robot); the second
                             # one exits with a message naming the running one (pid, config,
                             # start time). An absolute path (its directory is created if
                             # missing) | "" = no lock (tests and development only).
                             # default: /run/contourd/contourd.lock

test_signal:                 # Commissioning only (paper 5.1, static test): a square-wave set point.
  axis: none                 # none | dz | theta_x | theta_y. default: none (normal operation)
  amplitude: 0.0             # Peak in the axis' unit (mm for dz, deg for the angles), around its
                             # set point: it alternates set point + amplitude / - amplitude,
                             # starting high when motion starts; |set point| + amplitude must be
                             # less than the sensor range. 0 or more. default: 0
  frequency_hz: 0.1          # Square-wave frequency, Hz; 0.01 to 10. default: 0.1 (paper)
