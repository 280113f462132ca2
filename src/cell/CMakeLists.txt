# The virtual cell: contour-cell and the contourd_cell library its tests link.
find_package(mujoco 2.2 REQUIRED)
# Debian 12's mujoco::mujoco lists /usr/include/libqhull_r/ (from libqhull-dev, which
# libmujoco-dev does not pull in); CMake refuses targets with missing include paths, and MuJoCo's
# public headers do not need it: keep only the directories that exist.
get_target_property(mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(mujoco_existing_includes "")
foreach(dir IN LISTS mujoco_includes)
  if(EXISTS "${dir}")
    list(APPEND mujoco_existing_includes "${dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${mujoco_existing_includes}")

# The cell's rooms (tools/layers.txt): geometry (poses after ABB's RAPID manual), rapid (the RAPID
# engine), sim (the simulator); this folder is the program that joins them: the controllers that
# run the module against the simulated robot, the robot's sockets, the clocks, the command line.
add_subdirectory(geometry)
add_subdirectory(rapid)
add_subdirectory(sim)

add_library(contourd_cell STATIC
  cell.cpp
  clocks.cpp
  egm_endpoint.cpp
  egm_messages.cpp
  options.cpp
  rapid_controller.cpp
  rapid_egm.cpp
  rapid_io.cpp
  rapid_motion.cpp
  rapid_sockets.cpp
  rapid_world_specs.cpp
  robot_server.cpp
  run_result.cpp
  scenario.cpp
  scenario_json.cpp)
# The program's own headers are private to it; its tests (tests/cell) see them through this.
target_include_directories(contourd_cell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(contourd_cell
  PUBLIC contourd_cell_sim contourd_cell_rapid contourd_cell_geometry contourd_protocol
         contourd_util contourd_yaml contourd_vocabulary Eigen3::Eigen
  PRIVATE contourd_protocol_egm_pb)

add_executable(contour-cell main.cpp)
target_link_libraries(contour-cell PRIVATE contourd_cell)
target_compile_definitions(contour-cell PRIVATE
  CONTOURD_CELL_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/presets"
  CONTOURD_CELL_RAPID_MODULE="${CMAKE_SOURCE_DIR}/rapid/ContourServer.mod"
  CONTOURD_CELL_RAPID_EGM_MODULE="${CMAKE_SOURCE_DIR}/rapid/ContourEGM.mod")
# Optional: `cmake --install build --component cell` (a plain install and the .deb leave it out).
install(TARGETS contour-cell RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cell EXCLUDE_FROM_ALL)
