# Tests of the virtual cell (src/cell). The daemon-compatibility test also needs the daemon's
# config loader and IIO reader.
if(NOT CONTOURD_BUILD_CELL)
  return()
endif()

contourd_test(cell_tests
  cell_fixture.cpp
  cell_params_test.cpp
  cli_test.cpp
  closed_loop_test.cpp
  contact_statics_test.cpp
  geometry_test.cpp
  physics_test.cpp
  motion_model_test.cpp
  rapid_pose_test.cpp
  rapid_egm_test.cpp
  rapid_protocol_test.cpp
  reply_latency_test.cpp
  run_end_test.cpp
  scenario_loader_test.cpp
  sysfs_writer_test.cpp
  LIBS contourd_cell contourd_protocol_egm_pb)
target_include_directories(cell_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The CLI tests run the binary.
add_dependencies(cell_tests contour-cell)

# The RAPID engine (src/cell/rapid).
add_subdirectory(rapid)

# The cell judges the daemon: its poses follow ABB's RAPID manual on their own (and
# tools/check-layers keeps every other daemon room out of src/cell). Only this test sees both the
# daemon's conventions and the cell's poses, and requires them to agree.
contourd_test(cell_conventions_crosscheck_test
  conventions_crosscheck_test.cpp
  LIBS contourd_control contourd_cell)

contourd_test(cell_daemon_compat_tests
  cell_fixture.cpp
  daemon_compat_test.cpp
  LIBS contourd_cell contourd_config contourd_io contourd_protocol_egm_pb)
target_include_directories(cell_daemon_compat_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# tools/run-scenario with this tree's cell and daemon (any Python 3: the runner needs only the
# standard library).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cell.run_scenario
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_scenario_test.py
          ${CMAKE_SOURCE_DIR} $<TARGET_FILE:contour-cell> $<TARGET_FILE:contourd>)
set_tests_properties(cell.run_scenario PROPERTIES TIMEOUT 180)

# Every shipped configuration's workspace box inside the RAPID modules' own bound.
add_test(NAME cell.workspace_bounds
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/workspace_bounds_test.py
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(cell.workspace_bounds PROPERTIES TIMEOUT 120)

# The paper's experiments, asserted from the cell's ground truth.
add_test(NAME cell.paper_experiments
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/experiments_test.py
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(cell.paper_experiments PROPERTIES TIMEOUT 600)
contourd_slow(cell.paper_experiments)

# The predictive mode against the paper's law (src/control/README.md), from the same ground truth.
add_test(NAME cell.predictive_experiments
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/predictive_experiments_test.py
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(cell.predictive_experiments PROPERTIES TIMEOUT 600)
contourd_slow(cell.predictive_experiments)

# The predictive mode never worse than the paper's law: four made surfaces at 75 and 100 mm/s over
# seeds 1-5, each beside the paper's law, and the egm preset at 250 mm/s.
add_test(NAME cell.predictive_surfaces
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/predictive_surfaces_test.py
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(cell.predictive_surfaces PROPERTIES TIMEOUT 900)
contourd_slow(cell.predictive_surfaces)

# The paper's traverse at 100, 50 and 25 % speed override: no watchdog stop, no daemon fault, and
# the robot's lag in the daemon's telemetry growing with 100 / override.
add_test(NAME cell.speed_override
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/speed_override_test.py
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(cell.speed_override PROPERTIES TIMEOUT 600)

# The sync wire: the module's PulseDO on the cell's simulated GPIO chip, read by the daemon's
# libgpiod code through the stand-in, in real time (a healthy wire, a missing pulse, a double
# pulse, a wire stuck high).
add_test(NAME cell.gpio_wire
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/gpio_wire_test.py
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(cell.gpio_wire PROPERTIES TIMEOUT 600)

# The cell runs the shipped configuration: its site overlay changes no gain, limit or timing.
add_test(NAME cell.site_overlay
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/site_overlay_test.py
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(cell.site_overlay PROPERTIES TIMEOUT 120)

# The daemon's GpiodSync against the cell's chip, through the stand-in, preloaded.
add_executable(cell_gpio_wire_tests gpio_wire_unit_test.cpp)
target_link_libraries(cell_gpio_wire_tests PRIVATE contourd_cell_gpio contourd_io contourd_util
                      contourd_test_main GTest::gmock Threads::Threads)
target_compile_definitions(cell_gpio_wire_tests PRIVATE CONTOURD_BINARY_DIR="${CMAKE_BINARY_DIR}")
set_target_properties(cell_gpio_wire_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(cell_gpio_wire_tests contour-cell-gpiod contourd)
gtest_discover_tests(cell_gpio_wire_tests DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  PROPERTIES ENVIRONMENT "LD_PRELOAD=$<TARGET_FILE:contour-cell-gpiod>")
contourd_slow(cell.gpio_wire)
