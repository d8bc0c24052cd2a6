# One GoogleTest executable with every stage's tests (each stage lists its own
# test files in its sherd_stage() call), discovered case by case for ctest.
get_property(test_objects GLOBAL PROPERTY SHERD_TEST_OBJECTS)
set(objects "")
foreach(t IN LISTS test_objects)
  list(APPEND objects $<TARGET_OBJECTS:${t}>)
endforeach()
add_executable(sherd_tests ${objects})
target_link_libraries(sherd_tests PRIVATE ${test_objects} GTest::gtest_main)
gtest_discover_tests(sherd_tests TEST_FILTER "-Print*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# The print stage's cases, named print.* and labelled print (ctest -R print, ctest -L print).
gtest_discover_tests(sherd_tests TEST_FILTER "Print*" TEST_PREFIX "print." DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600 LABELS print)

# CLI tests: what a user sees (see tests/cli/).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()

# The scripts around the engine (scripts/*.mjs), with Node's own test runner.
find_program(SHERD_NODE node)
if(SHERD_NODE)
  add_test(NAME scripts.wasm-invokes COMMAND ${SHERD_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/scripts/wasm_invokes_test.mjs)
  set_tests_properties(scripts.wasm-invokes PROPERTIES TIMEOUT 300)
  add_test(NAME scripts.clean-stl COMMAND ${SHERD_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/scripts/clean_stl_test.mjs)
endif()

# puzzle.glb and viewer.html of a real small puzzle: the GLB read independently, the page played
# in Debian's chromium (puppeteer-core); a skip, not a pass, where chromium cannot start.
find_program(SHERD_PYTHON3 python3)
if(SHERD_NODE AND SHERD_PYTHON3)
  add_test(NAME viewer.browser-play
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/browser_e2e.sh $<TARGET_FILE:sherd>
                   ${CMAKE_CURRENT_BINARY_DIR}/viewer-browser)
  set_tests_properties(viewer.browser-play PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
                       LABELS viewer)
endif()
add_test(NAME viewer.error-before-verify
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.sh "manifest.json is missing: run `sherd verify` first"
                 $<TARGET_FILE:sherd> viewer ${CMAKE_CURRENT_SOURCE_DIR}/cli/data/cube.json -o ${CMAKE_CURRENT_BINARY_DIR}/viewer-no-manifest)
set_tests_properties(viewer.error-before-verify PROPERTIES LABELS viewer)
