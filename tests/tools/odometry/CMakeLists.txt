# `rtr odometry` on a Boreas-layout sequence the test renders itself (PNG scans through the Boreas
# writer of sensors/radar/).
rtr_add_test(tools_odometry_command_test RUNS_RTR
  SOURCES odometry_command_test.cpp
  DEPS rtr_sensors rtr_tools_eval nlohmann_json::nlohmann_json)
