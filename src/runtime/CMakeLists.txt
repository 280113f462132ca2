add_library(contourd_runtime STATIC
  cycle.cpp
  link_report.cpp
  predictive_mode.cpp
  model_prediction.cpp
  fault_monitor.cpp
  run_clock.cpp
  test_signal.cpp
  state_machine.cpp
  realtime.cpp
  telemetry_writer.cpp
  fault.cpp
  egm_target.cpp)
contourd_room_headers(contourd_runtime runtime)
target_link_libraries(contourd_runtime
  PUBLIC contourd_config contourd_control contourd_prediction contourd_safety contourd_io
         contourd_protocol contourd_util Boost::boost Threads::Threads
  PRIVATE spdlog::spdlog)
