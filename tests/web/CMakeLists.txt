# web.page: the results page (web/) in a real headless browser (Debian's chromium driven by
# playwright-core from npm) against a real wgserverd on a loopback port. See docs/web.md.
find_program(WG_NODE_EXECUTABLE node)
find_program(WG_NPM_EXECUTABLE npm)
if(NOT WG_NODE_EXECUTABLE OR NOT WG_NPM_EXECUTABLE)
  message(WARNING "node/npm not found: the web.page test is not registered (scripts/install-deps.sh installs them)")
  return()
endif()

add_test(NAME web.page COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-tests.sh)
set_tests_properties(web.page PROPERTIES
  ENVIRONMENT "WGSERVERD=$<TARGET_FILE:wgserverd>;WEB_ROOT=${PROJECT_SOURCE_DIR}/web;WEB_TEST_WORK=${CMAKE_CURRENT_BINARY_DIR};SCREENSHOT_DIR=${CMAKE_CURRENT_BINARY_DIR}/screenshots"
  TIMEOUT 600
  PROCESSORS 2
  LABELS "web")
