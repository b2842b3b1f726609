rtr_add_test(autonomy_common_test
  SOURCES lie_test.cpp random_test.cpp kdtree_test.cpp nearest_grid_test.cpp sliding_grid_test.cpp time_test.cpp
    robust_loss_test.cpp
  DEPS rtr_autonomy_common)
