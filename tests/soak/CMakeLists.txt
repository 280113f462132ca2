# The soak run: 20,000 cycles at 4 ms against the virtual cell with seeded faults.
if(NOT CONTOURD_BUILD_CELL)
  return()
endif()
add_test(NAME soak.faults_20000_cycles
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.py
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} 20000)
set_tests_properties(soak.faults_20000_cycles PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
contourd_slow(soak.faults_20000_cycles)
