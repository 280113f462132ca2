# What a build does not check of the tree's style: one test-file naming convention, and
# clang-format leaving every C++ source as it is.
add_test(NAME style.check
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/style_test.py ${CMAKE_SOURCE_DIR})
