# The sweep plan, runner (with a stand-in shell script for rtr run) and merge.
rtr_add_test(tools_sweep_test
  SOURCES sweep_plan_test.cpp sweep_runner_test.cpp sweep_merge_test.cpp
  DEPS rtr_tools_sweep)
