# rtr_sensors: Embree ray caster, FMCW radar, gyro, GPS, radar file formats
# (depends on worlds, autonomy/common, Embree; OpenCV and zlib for PNG files).
file(GLOB_RECURSE sensors_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
rtr_add_library(rtr_sensors SOURCES ${sensors_sources}
  DEPS rtr_worlds rtr_autonomy_common embree ${OpenCV_LIBS} ZLIB::ZLIB Threads::Threads)
