# The one validating YAML reader: the daemon's configuration and the virtual cell's scenarios,
# presets and tool file. Knows yaml-cpp and the shared vocabulary, nothing of the daemon.
add_library(contourd_yaml STATIC
  diagnostics.cpp
  document.cpp
  error.cpp
  joystick_script.cpp
  layers.cpp
  layers_listing.cpp
  map_reader.cpp
  range.cpp
  values.cpp)
contourd_room_headers(contourd_yaml yaml)
target_link_libraries(contourd_yaml PUBLIC contourd_vocabulary yaml-cpp)
