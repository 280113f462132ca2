# The RAPID engine (README.md): loads and runs a RAPID module for the virtual cell.
# It knows the language and the pure built-ins; the cell registers the world's routines.
add_library(contourd_cell_rapid STATIC
  builtins.cpp
  builtins_eventlog.cpp
  builtins_interrupts.cpp
  builtins_math.cpp
  builtins_pose.cpp
  builtins_rawbytes.cpp
  builtins_string.cpp
  builtins_time.cpp
  checker.cpp
  engine.cpp
  errors.cpp
  format.cpp
  interpreter.cpp
  interrupts.cpp
  lexer.cpp
  operators.cpp
  parser.cpp
  predefined.cpp
  routines.cpp
  types.cpp
  value.cpp)
# Its one public header is include/contourd/cell/rapid/engine.hpp (with the values it hands
# out, value.hpp); the phases (lexer, parser, checker, interpreter, built-ins) are private here.
contourd_room_headers(contourd_cell_rapid cell/rapid)
target_link_libraries(contourd_cell_rapid PUBLIC contourd_cell_geometry PRIVATE Threads::Threads)
