#pragma once
// `mavex view`: one self-contained HTML page (data, three.js and the viewer inlined; no network,
// opens from file://) that replays a run directory written with output.recording (docs/viewer.md).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mavex::viewer {

struct PageOptions {
  int free_stride = 0;  // free space: every n-th voxel along each axis (0: chosen for at most max_free_points)
  std::int64_t max_free_points = 400'000;
  std::int64_t max_mesh_edges = 400'000;  // the world's wireframe is left out above this
  bool world_mesh = true;                 // load the world (from config.yaml) for its wireframe
};

/// What a page holds, for the command's report and tests.
struct PageStats {
  std::int64_t frames = 0;
  std::int64_t iterations = 0;
  std::int64_t occupied_final = 0;  // occupied voxels at the last frame
  std::int64_t occupied_ever = 0;   // voxels occupied at some frame (the page's instances)
  std::int64_t free_points = 0;     // free voxels shown (after the stride)
  int free_stride = 1;
  std::int64_t mesh_edges = 0;
  std::string mesh_note;  // why the wireframe is missing, if it is
  std::size_t bytes = 0;  // of the HTML
};

/// Builds the page of one run, or of several side by side on one clock (same world). Throws
/// RuntimeError naming the file for a run directory without a replay or with unreadable files.
std::string ReplayPage(const std::vector<std::filesystem::path>& run_dirs, const PageOptions& options,
                       std::vector<PageStats>* stats = nullptr);

}  // namespace mavex::viewer
