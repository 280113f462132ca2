# The cell's poses after ABB's RAPID manual (include/contourd/cell/geometry/): the RAPID engine and
# the simulator both compute with them; nothing of the daemon's conventions.
add_library(contourd_cell_geometry STATIC pose.cpp)
contourd_room_headers(contourd_cell_geometry cell/geometry)
target_link_libraries(contourd_cell_geometry PUBLIC Eigen3::Eigen)
