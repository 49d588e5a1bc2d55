# libmavex_viewer: `mavex view`, a run's replay as one self-contained HTML page (docs/viewer.md).
# The page's code (web/) and three.js (Debian's libjs-three, r111) are compiled in as strings, so
# the program needs no files at view time and the page no network.
set(MAVEX_THREE_DIR /usr/share/javascript/three CACHE PATH "libjs-three's folder (three.min.js, examples/js/controls/)")
foreach(file three.min.js examples/js/controls/OrbitControls.js)
  if(NOT EXISTS ${MAVEX_THREE_DIR}/${file})
    message(FATAL_ERROR "${MAVEX_THREE_DIR}/${file} not found: install libjs-three (scripts/setup.sh does)")
  endif()
endforeach()
set(assets
  kViewerHtml=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.html
  kViewerCss=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.css
  kViewerUtilJs=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer_util.js
  kRunViewJs=${CMAKE_CURRENT_SOURCE_DIR}/web/run_view.js
  kViewerJs=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.js
  kThreeJs=${MAVEX_THREE_DIR}/three.min.js
  kOrbitControlsJs=${MAVEX_THREE_DIR}/examples/js/controls/OrbitControls.js)
set(asset_files)
foreach(asset IN LISTS assets)
  string(REGEX REPLACE "^[A-Za-z0-9_]+=" "" file "${asset}")
  list(APPEND asset_files ${file})
endforeach()
string(REPLACE ";" "|" asset_arg "${assets}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp -DASSETS=${asset_arg} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${asset_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the viewer's page and three.js"
  VERBATIM)

add_library(mavex_viewer STATIC src/replay_page.cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
target_include_directories(mavex_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mavex_viewer PUBLIC mavex_core PRIVATE mavex_sim mavex_experiments nlohmann_json::nlohmann_json)

if(MAVEX_BUILD_TESTS)
  add_executable(viewer_tests tests/replay_page_test.cpp)
  target_link_libraries(viewer_tests PRIVATE mavex_viewer mavex_sim mavex_test_support GTest::gtest_main)
  gtest_discover_tests(viewer_tests PROPERTIES LABELS unit)
endif()
