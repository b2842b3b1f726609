# `rtr mpc track` and `rtr bench mpc` as a user runs them: exit codes, JSON keys, usage errors.
add_test(NAME cli.mpc COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpc_cli_test.sh $<TARGET_FILE:rtr>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.mpc PROPERTIES LABELS cli)
