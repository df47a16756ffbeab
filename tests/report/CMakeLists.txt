# The HTML report checked in a real browser (headless Chromium, installed by scripts/setup.sh):
# a small suite is run, reported, loaded; the test fails on a console message of the page, a broken
# image, a broken link or anchor, or a table wider than the page, and saves a screenshot.
add_test(NAME report.browser_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_check.sh $<TARGET_FILE:areabench>
                 ${PROJECT_SOURCE_DIR}/instances ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(report.browser_check PROPERTIES TIMEOUT 300)

# The adaptive-routing section (issue 10) in the browser: instances/suites/routing-smoke.json (the
# two-regime instance, every routing rule; ~15 s CPU) run, reported and loaded; the section with
# its charts (bars, candidate tree, per-truth choices, where adaptivity pays) must be there and drawn.
add_test(NAME report.browser_check_routing
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_check.sh $<TARGET_FILE:areabench>
                 ${PROJECT_SOURCE_DIR}/instances ${CMAKE_CURRENT_BINARY_DIR}/work-routing
                 ${PROJECT_SOURCE_DIR}/instances/suites/routing-smoke.json routing- 4)
set_tests_properties(report.browser_check_routing PROPERTIES TIMEOUT 300)

# The interactive report (issue 21) driven by puppeteer-core (bench/runner/web/package.json,
# installed into the build tree by the runner's configure step): sorting, filtering, hover values,
# no network request, a non-blank first screen, one leaderboard row per (instance, problem).
add_test(NAME report.interactive
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interactive_check.sh $<TARGET_FILE:areabench>
                 ${PROJECT_SOURCE_DIR}/instances ${CMAKE_CURRENT_BINARY_DIR}/work-interactive
                 ${CMAKE_BINARY_DIR}/web/node_modules)
set_tests_properties(report.interactive PROPERTIES TIMEOUT 300)
