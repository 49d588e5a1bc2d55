// `mavex view`: a run's replay as one HTML file (viewer/, docs/viewer.md).
#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "mavex/core/errors.h"
#include "mavex/sim/files.h"
#include "mavex/viewer/replay_page.h"

namespace mavex::cli {
namespace fs = std::filesystem;

int View(const ViewArgs& args) {
  viewer::PageOptions options;
  options.free_stride = args.free_stride;
  options.world_mesh = args.world;
  std::vector<viewer::PageStats> stats;
  const std::string page = viewer::ReplayPage(args.run_dirs, options, &stats);
  const fs::path out = !args.out_file.empty()      ? fs::path(args.out_file)
                       : args.run_dirs.size() == 1 ? args.run_dirs[0] / "replay.html"
                                                   : fs::path("view.html");
  sim::WriteFileAtomically(out, page);
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const viewer::PageStats& s = stats[i];
    std::cout << args.run_dirs[i].string() << ": " << s.frames << " frames, " << s.iterations << " iterations, "
              << s.occupied_final << " occupied voxels at the end (" << s.occupied_ever << " ever), " << s.free_points
              << " free points (stride " << s.free_stride << ")"
              << (s.mesh_note.empty() ? ", world " + std::to_string(s.mesh_edges) + " edges" : ", world " + s.mesh_note)
              << "\n";
  }
  std::cout << "  page  " << out.string() << " (" << (page.size() + 512 * 1024) / (1024 * 1024) << " MB)\n";
  if (args.open) {  // the desktop's handler, else a browser on PATH; in the background
    const std::string file = fs::absolute(out).string();
    std::string opener;
    for (const char* candidate : {"xdg-open", "chromium", "firefox"}) {
      if (std::system(("command -v " + std::string(candidate) + " > /dev/null 2>&1").c_str()) == 0) {
        opener = candidate;
        break;
      }
    }
    if (opener.empty() || file.find('\'') != std::string::npos) {
      std::cerr << "mavex view: no xdg-open, chromium or firefox to open " << file << " with; open it in a browser\n";
    } else {
      std::system((opener + " '" + file + "' > /dev/null 2>&1 &").c_str());
    }
  }
  return 0;
}

}  // namespace mavex::cli
