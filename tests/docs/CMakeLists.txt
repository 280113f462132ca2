# The documents held to their rules (tests/docs/docs_test.py): README.md short with the rooms' map
# on its first screen, every generated section where its command writes it, the fault table
# complete, links that resolve; and no mention of this project's tracker by number anywhere in
# the tree, each one reported as file:line.
add_test(NAME docs.readme
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${CMAKE_SOURCE_DIR} Documents)
add_test(NAME docs.tracker_numbers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py ${CMAKE_SOURCE_DIR}
          TrackerNumbers)
