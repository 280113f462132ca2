# tools/harness, the Python package behind tools/run-scenario, the soak and tools/bench (Debian's
# Python, standard library only): the frame layout it parses from rapid/PROTOCOL.md against the
# document's test vectors, and its YAML text edits.
add_test(NAME harness.protocol
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/protocol_test.py)
add_test(NAME harness.yaml_text
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/yaml_text_test.py)
add_test(NAME harness.command_lag
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/summary_lag_test.py)
