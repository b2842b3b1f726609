# rtr_sensors: Embree ray caster, FMCW radar, gyro, GPS, radar file formats
# (depends on worlds, autonomy/common, Embree; OpenCV and zlib for PNG files).
file(GLOB_RECURSE sensors_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
rtr_add_library(rtr_sensors SOURCES ${sensors_sources}
  DEPS rtr_worlds rtr_autonomy_common embree ${OpenCV_LIBS} ZLIB::ZLIB Threads::Threads)

# GCC 12-14 with -fsanitize=address reports std::function members inside <regex> as "maybe
# uninitialized", a false positive (gcc.gnu.org/bugzilla/show_bug.cgi?id=105616) that -Werror turns
# into a build failure. Only the sanitizer build of the file that uses std::regex drops the warning;
# the normal build keeps it.
if(RTR_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(radar/radiate_png.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
