contourd_test(prediction_test
  surface_fit_test.cpp
  command_chain_test.cpp
  lag_estimate_test.cpp
  tool_prediction_test.cpp
  tool_predictor_test.cpp
  planner_track_test.cpp
  turn_memory_test.cpp
  LIBS contourd_prediction)
# Its own executable: it replaces malloc and friends to count heap calls.
contourd_test(prediction_alloc_test prediction_alloc_test.cpp LIBS contourd_prediction contourd_fakes)
