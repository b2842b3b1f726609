rtr_add_test(autonomy_odometry_test
  SOURCES jacobian_test.cpp gyro_test.cpp icp_test.cpp odometry_test.cpp plane_voxel_map_test.cpp
  DEPS rtr_autonomy_odometry rtr_tools_eval)
