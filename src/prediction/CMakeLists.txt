add_library(contourd_prediction STATIC
  surface_fit.cpp
  command_chain.cpp
  lag_estimate.cpp
  planner_track.cpp
  tool_predictor.cpp
  turn_memory.cpp)
contourd_room_headers(contourd_prediction prediction)
target_link_libraries(contourd_prediction PUBLIC contourd_control Eigen3::Eigen)
