if(CONTOURD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(control_cycle_bench control_cycle_bench.cpp)
  target_link_libraries(control_cycle_bench PRIVATE contourd_control benchmark::benchmark)
  set_target_properties(control_cycle_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  # Keep the benchmark working: a short run in ctest (it asserts nothing about time).
  add_test(NAME bench.control_cycle_runs
    COMMAND control_cycle_bench --benchmark_min_time=0.01 --benchmark_format=json)
endif()

# tools/bench (tools/bench.md): the control law run N times for callgrind's instruction count, a
# paced robot stand-in for the daemon runs, and the quick benchmark run itself. The test asserts
# only that the run completes and that report.json holds well-formed numbers, never a timing.
if(CONTOURD_BUILD_BENCH)
  add_executable(control_cycle_count control_cycle_count.cpp)
  target_link_libraries(control_cycle_count PRIVATE contourd_control)
  add_executable(paced_robot paced_robot.cpp)
  target_link_libraries(paced_robot PRIVATE contourd_protocol contourd_util)
  # The EGM robot's side, in libprotobuf (not contourd's codec).
  add_executable(paced_egm_robot paced_egm_robot.cpp)
  target_link_libraries(paced_egm_robot PRIVATE contourd_protocol_egm_pb contourd_util)
  set_target_properties(control_cycle_count paced_robot paced_egm_robot PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  # Preloaded into contourd by the bench: heap calls per thread, read while it runs.
  add_library(contourd_alloc_count MODULE alloc_count_shim.cpp)
  target_include_directories(contourd_alloc_count PRIVATE ${CMAKE_SOURCE_DIR}/tests/fakes)
  set_target_properties(contourd_alloc_count PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib PREFIX "lib")
  add_test(NAME bench.quick
    COMMAND ${CMAKE_SOURCE_DIR}/tools/bench --quick --build-dir ${CMAKE_BINARY_DIR}
            --out ${CMAKE_BINARY_DIR}/bench-quick)
  set_tests_properties(bench.quick PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
  contourd_slow(bench.quick)
endif()

# tools/bench's own helpers (Debian's Python, standard library): the report checker that
# bench.quick relies on, and the statistics and file generation behind the report.
add_test(NAME bench.report_schema
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench_schema_test.py)
add_test(NAME bench.helpers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench_helpers_test.py)
