# Virtual cell preset "egm": the IRC5 running rapid/ContourEGM.mod, Externally Guided Motion in
# pose mode (include/contourd/cell/sim/egm_controller.hpp). The controller streams an EgmRobot every 4 ms
# (EGMActPose \SampleRate, the module's SAMPLE_RATE_MS) and puts each EgmSensor's pose, low-passed
# at the module's LP_FILTER_HZ, on the path; the servo then follows with a pure delay, EGM's dead
# time. The message rate is not the lag: users of EGM on IRC5 measured 70 to 80 ms from a reference
# to the robot's motion, 40 to 50 ms after tuning (ros-industrial/abb_libegm issue 49), and a dead
# time of about 50 ms under position and velocity references (ros-industrial/abb_libegm issue
# 111). 50 ms here, plus the 20 Hz filter's 8 ms time constant: about 58 ms from a reference to
# motion, inside that range. src/cell/README.md. Every key is required.

robot:
  interface: egm               # socket | egm
  cycle_s: 0.004               # EgmRobot period: the daemon's cycle.period_s.
  lookahead_moves: 2           # (MoveL look-ahead; EGM queues no moves.)
  servo_lag:
    model: delay               # first_order | delay
    time_s: 0.050              # EGM's dead time from the filtered reference to the TCP.
  move_time_jitter_s: 0.0      # (MoveL only.)

lockstep:
  sensor_read_s: 0.001         # The daemon reads the sensors 1 ms after each EgmRobot.
  command_arrival_s: 0.002     # Its EgmSensor reaches the controller 1 ms after that.
  wall_timeout_s: 5.0
