# tools/render: cameras and run-directory reading (no GL), pictures of known scenes through headless
# EGL (pixels checked where the geometry must project), and `rtr render` on the fixture run
# directory tests/data/runs/render_run (frames and MP4).
rtr_add_test(tools_render_test RUNS_RTR
  SOURCES camera_test.cpp run_data_test.cpp scene_renderer_test.cpp render_command_test.cpp
  DEPS rtr_render)
