# The rtr command line as a user runs it: exit codes and messages. Every tests/tools/*_test.sh is a
# ctest test `cli.<name>` run from the source root as `bash script RTR_BINARY SHARED_DIR`.
file(GLOB cli_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.sh)
foreach(script ${cli_scripts})
  get_filename_component(stem ${script} NAME_WE)
  string(REGEX REPLACE "_?cli_test$" "" name "${stem}")
  if(name STREQUAL "")
    set(name basics)
  endif()
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:rtr> ${PROJECT_SOURCE_DIR}/../shared
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endforeach()
