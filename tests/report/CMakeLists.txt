# The HTML report checked in a real browser (headless Chromium, installed by scripts/setup.sh):
# a small suite is run, reported, loaded; the test fails on a console message of the page, a broken
# image, a broken link or anchor, or a table wider than the page, and saves a screenshot.
add_test(NAME report.browser_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_check.sh $<TARGET_FILE:areabench>
                 ${PROJECT_SOURCE_DIR}/instances ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(report.browser_check PROPERTIES TIMEOUT 300)
