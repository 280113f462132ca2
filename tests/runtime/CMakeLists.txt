contourd_test(runtime_test state_machine_test.cpp realtime_test.cpp telemetry_writer_test.cpp
  predictive_mode_test.cpp
  LIBS contourd_runtime contourd_fakes)
contourd_test(cycle_test cycle_test.cpp fault_injection_test.cpp egm_fault_injection_test.cpp
  LIBS contourd_runtime contourd_fakes)
# Its own executable: it replaces the global operator new to count allocations.
contourd_test(cycle_alloc_test cycle_alloc_test.cpp LIBS contourd_runtime contourd_fakes)
