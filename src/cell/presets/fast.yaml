# Virtual cell preset "fast": the same RAPID socket module at the shortest move time it accepts
# (MOVE_TIME_MIN_S: 20 ms), with a servo that follows in tens of ms: the fastest cycle the socket
# interface can honestly claim. contour-cell --preset fast; src/cell/README.md. Every key is
# required.

robot:
  interface: socket            # socket: the RAPID module over TCP (time-specified MoveL) | egm
  cycle_s: 0.020               # Nominal cycle: the daemon's cycle.period_s and move time.
  lookahead_moves: 2           # The program pointer runs 2 moves ahead of the robot.
  servo_lag:
    model: first_order         # first_order | delay
    time_s: 0.012              # Servo time constant behind the planned path.
  move_time_jitter_s: 0.002    # Up to 2 ms extra per move, seeded.

lockstep:
  sensor_read_s: 0.002         # The daemon's cycle.sync_delay_s.
  command_arrival_s: 0.003     # Its command reaches the robot 1 ms after reading.
  wall_timeout_s: 5.0
