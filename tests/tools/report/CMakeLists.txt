# report.html in a browser (label `browser`): headless Chromium's screenshot of the tiny_run report
# must show the tables and every figure. Needs chromium and python3-pil (tools/deps/debian.txt).
# Debian's python3 (the one python3-pil is built for), even when another comes first on PATH.
find_program(RTR_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(RTR_DEBIAN_PYTHON3 python3)
add_test(NAME browser.report_html
         COMMAND ${RTR_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.py --rtr $<TARGET_FILE:rtr>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(browser.report_html PROPERTIES LABELS browser TIMEOUT 600)
