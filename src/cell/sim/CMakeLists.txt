# The simulator (include/contourd/cell/sim/): the robot's motion as a controller executes it, the
# compliant tool and the surface in MuJoCo, the potentiometers' ADC and its IIO files, and the
# ground truth; the presets it reads (src/cell/presets/). It knows nothing of RAPID.
add_library(contourd_cell_sim STATIC
  adc.cpp
  cell_params.cpp
  egm_controller.cpp
  mjcf.cpp
  motion_model.cpp
  plate_collision.cpp
  plate_contact.cpp
  run_end.cpp
  step_truth.cpp
  surface.cpp
  sysfs_writer.cpp
  tool_physics.cpp
  truth_log.cpp)
contourd_room_headers(contourd_cell_sim cell/sim)
target_link_libraries(contourd_cell_sim
  PUBLIC contourd_cell_geometry contourd_util contourd_yaml Eigen3::Eigen
  PRIVATE mujoco::mujoco)
