# The page in a real headless Chromium (needs node, Debian's chromium and web/node_modules from
# scripts/vendor_web.sh). It runs one whole quick campaign, so it runs alone.
find_program(NODE node)
find_program(CHROMIUM NAMES chromium chromium-browser)
if(NODE AND CHROMIUM AND EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/playwright-core)
  add_test(NAME web_page_campaign
           COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/page_test.mjs $<TARGET_FILE:soilcal> ${PROJECT_SOURCE_DIR}/web
                   ${PROJECT_BINARY_DIR}/artifacts)
  set_tests_properties(web_page_campaign PROPERTIES RUN_SERIAL TRUE TIMEOUT 1800 ENVIRONMENT CHROMIUM=${CHROMIUM})
else()
  message(WARNING "web page test disabled: needs node, chromium and web/node_modules (scripts/vendor_web.sh)")
endif()
