rtr_add_test(architecture_test SOURCES include_rules_test.cpp)
# std::regex under GCC's AddressSanitizer: the false "maybe uninitialized" warning of GCC bug
# 105616 (see sensors/CMakeLists.txt); the normal build keeps the warning.
if(RTR_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(include_rules_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
