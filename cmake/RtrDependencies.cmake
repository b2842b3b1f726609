# Every third-party dependency, found once. Debian package names are in tools/deps/debian.txt.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(embree 3 REQUIRED)
find_package(Bullet REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(tinyobjloader REQUIRED)
# Headless OpenGL ES 3 for `rtr render` (tools/render/): libEGL (Mesa's surfaceless platform) and
# libGLESv2 through glvnd.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)
if(RTR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark QUIET)
endif()

# yaml-cpp 0.7's exported target name differs across packagings.
if(TARGET yaml-cpp::yaml-cpp)
  set(RTR_YAML_TARGET yaml-cpp::yaml-cpp)
else()
  set(RTR_YAML_TARGET yaml-cpp)
endif()
