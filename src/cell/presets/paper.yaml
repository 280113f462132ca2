# Virtual cell preset "paper": the IRB2400 timing of the paper (150 ms cycle, time-specified
# fly-by moves, 800 ms lag on a step change). contour-cell --preset paper; src/cell/README.md.
# Every key is required. What the RAPID program decides (its watchdog, the per-cycle limits) is
# in the module it runs (rapid/ContourServer.mod), not here.

robot:
  interface: socket            # socket: the RAPID module over TCP (time-specified MoveL) | egm
  cycle_s: 0.150               # Nominal cycle: the daemon's cycle.period_s and move time.
  lookahead_moves: 3           # MoveL with a fly-by zone returns while up to this many moves are
                               # unfinished: the program pointer runs 3 moves ahead of the robot.
  servo_lag:
    model: first_order         # first_order | delay
    time_s: 0.08               # Servo time constant behind the planned path.
  move_time_jitter_s: 0.040    # A move takes its \T plus 0 to 40 ms (paper 4.1), seeded.

lockstep:
  sensor_read_s: 0.010         # After each status frame the daemon reads the sensors: its
                               # cycle.sync_delay_s. Truth rows are taken then (both clocks).
  command_arrival_s: 0.012     # ... and its command reaches the robot: delay + 0.5 ms read +
                               # 1.5 ms transfer (paper 4.1). Lockstep clock only.
  wall_timeout_s: 5.0          # Lockstep: real time to wait for a command before counting it
                               # missing (the watchdog then trips in simulated time).
