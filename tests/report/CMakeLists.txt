# famcbench report (bench/runner/report.h): Python tests under Debian's
# interpreter (/usr/bin/python3, which sees python3-selenium), run on the
# famcbench of this build. The browser test drives Debian's headless
# Chromium through chromedriver; scripts/install-deps.sh installs both, so a
# missing browser fails the test instead of skipping it.
set(famc_report_python /usr/bin/python3)
add_test(NAME "report:site contents, real decoder output and bad input"
         COMMAND ${famc_report_python} "${CMAKE_CURRENT_SOURCE_DIR}/test_report_cli.py" "$<TARGET_FILE:famcbench>")
add_test(NAME "report:pages in headless Chromium"
         COMMAND ${famc_report_python} "${CMAKE_CURRENT_SOURCE_DIR}/test_report_browser.py" "$<TARGET_FILE:famcbench>")
set_tests_properties("report:pages in headless Chromium" PROPERTIES
  ENVIRONMENT "FAMC_REPORT_SCREENSHOTS=${PROJECT_BINARY_DIR}/report-screenshots" TIMEOUT 600)
set_tests_properties("report:site contents, real decoder output and bad input" PROPERTIES TIMEOUT 600)
