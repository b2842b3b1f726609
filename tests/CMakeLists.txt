# Every tests/<folder>[/<module>]/CMakeLists.txt defines that module's test executable(s).
# Labels: unit (in-process tests, always), scenario (short scenarios, always), cli (tests that run
# the rtr binary, always), slow (a closed loop of minutes, always), long (route scenarios, soaks and
# kill loops: tools/test --all). The sanitizer job (tools/test --sanitize) runs unit and scenario.
file(GLOB_RECURSE test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list_file ${test_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()

# The in-process test executables (not the rtr command line): what the sanitizer job builds.
get_property(inprocess_tests GLOBAL PROPERTY RTR_INPROCESS_TESTS)
add_custom_target(rtr_inprocess_tests)
add_dependencies(rtr_inprocess_tests ${inprocess_tests})
