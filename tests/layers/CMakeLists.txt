# The dependency graph between rooms (tools/layers.txt), held to the sources, the link lines and
# the README's map, and the one start-up error shape (util::Result); and proof on scratch trees
# that the check catches a wrong-way include and each other start-up error shape.
add_test(NAME layers.check COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check-layers)
add_test(NAME layers.check_catches_violations
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.py ${CMAKE_SOURCE_DIR})
# The build refuses the same includes: a probe compiled with each room's own flags.
add_test(NAME layers.build_probe
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/build_probe_test.py ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR})
