rtr_add_test(sensors_radar_io_test
  SOURCES boreas_png_test.cpp radiate_png_test.cpp scan_stats_test.cpp polar_render_test.cpp
    png_file_test.cpp
  DEPS rtr_sensors)
