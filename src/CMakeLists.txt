# One library per room; the graph they follow is tools/layers.txt. Header-only rooms:
add_library(contourd_util INTERFACE)
contourd_room_headers(contourd_util util)
add_library(contourd_vocabulary INTERFACE)
contourd_room_headers(contourd_vocabulary vocabulary)

add_subdirectory(protocol)
add_subdirectory(yaml)
add_subdirectory(control)
add_subdirectory(safety)
add_subdirectory(io)
add_subdirectory(config)
add_subdirectory(runtime)
add_subdirectory(hmi)
add_subdirectory(daemon)
# The virtual cell (src/cell/README.md): built unless CONTOURD_BUILD_CELL is OFF.
if(CONTOURD_BUILD_CELL)
  add_subdirectory(cell)
endif()
