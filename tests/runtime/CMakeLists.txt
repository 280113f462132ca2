contourd_test(runtime_test state_machine_test.cpp realtime_test.cpp telemetry_writer_test.cpp
  predictive_mode_test.cpp link_report_test.cpp edges_test.cpp
  LIBS contourd_runtime contourd_fakes)
contourd_test(cycle_test cycle_test.cpp fault_injection_test.cpp egm_fault_injection_test.cpp
  LIBS contourd_runtime contourd_fakes THREADED)
# Its own executable: it replaces the global operator new to count allocations.
contourd_test(cycle_alloc_test cycle_alloc_test.cpp LIBS contourd_runtime contourd_fakes THREADED)
# The cycle reads as its header says: run_once() is the header's stage list and nothing else, the
# predictive mode one collaborator, the link's report its own class (held on the sources).
add_test(NAME runtime.cycle_shape
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cycle_shape_test.py ${CMAKE_SOURCE_DIR})
