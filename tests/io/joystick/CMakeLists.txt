contourd_test(test_sdl_joystick
  test_joystick_script.cpp test_script_pacer.cpp test_sdl_joystick.cpp
  test_sdl_joystick_script.cpp
  LIBS contourd_io SDL2::SDL2)
# Its own executable: it replaces the global operator new to count allocations.
contourd_test(test_sdl_joystick_alloc test_sdl_joystick_alloc.cpp
  LIBS contourd_io contourd_fakes SDL2::SDL2)
# SdlVirtualJoystick (plugging sticks) is private to the io room.
target_include_directories(test_sdl_joystick PRIVATE ${CMAKE_SOURCE_DIR}/src/io)
target_include_directories(test_sdl_joystick_alloc PRIVATE ${CMAKE_SOURCE_DIR}/src/io)
