#pragma once
// The page's parts, compiled in by embed_assets.cmake (viewer/CMakeLists.txt).
namespace mavex::viewer {
extern const char* const kViewerHtml;       // web/viewer.html: the template with /*MAVEX_...*/ slots
extern const char* const kViewerCss;        // web/viewer.css
extern const char* const kViewerUtilJs;     // web/viewer_util.js: helpers (the global MavexView)
extern const char* const kRunViewJs;        // web/run_view.js: one run's scene (MavexView.RunView)
extern const char* const kViewerJs;         // web/viewer.js: the page
extern const char* const kThreeJs;          // three.min.js (libjs-three)
extern const char* const kOrbitControlsJs;  // examples/js/controls/OrbitControls.js (libjs-three)
}  // namespace mavex::viewer
