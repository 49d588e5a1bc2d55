// What plot_report.py draws: per world, explored volume and coverage bands on a shared time grid,
// top-down maps with one scale per world, and each planner's line style (StyleOf).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "mavex/core/errors.h"
#include "mavex/core/version.h"
#include "mavex/experiments/report.h"

namespace mavex::experiments {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

PlotStyle StyleOf(const std::string& goal_selector, const std::string& path_planner, const std::string& legend) {
  // The shipped planners keep their colours; others take one of the rest by a hash of their name.
  static const std::map<std::string, std::string> kShipped = {{"nearest_frontier+rrt_star", "#1f77b4"},
                                                              {"frontier_entropy+rrt_star", "#ff7f0e"},
                                                              {"nbvp+rrt_star", "#2ca02c"},
                                                              {"lattice_gain+lattice_coverage", "#d62728"},
                                                              {"lattice_gain+lattice_shortest", "#9467bd"},
                                                              {"frontier_tour+rrt_star", "#8c564b"}};
  static const char* const kOthers[] = {"#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  static const char* const kStyles[] = {"-", "--", ":", "-."};
  const auto fnv1a = [](const std::string& text) {
    std::uint64_t h = 1469598103934665603ull;
    for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    return h;
  };
  const std::string planner = goal_selector + "+" + path_planner;
  const auto shipped = kShipped.find(planner);
  PlotStyle style;
  style.colour = shipped != kShipped.end() ? shipped->second : kOthers[fnv1a(planner) % 4];
  style.line_style = kStyles[fnv1a(legend) % 4];
  return style;
}

// Per world, a band of explored volume and coverage per group on a shared time grid; top-down
// maps with one scale per world.
nlohmann::ordered_json PlotData(const std::vector<Group>& groups) {
  Json data;
  data["mavex_version"] = Version();
  std::vector<std::string> worlds;  // panels: a world at one map resolution
  for (const Group& g : groups) {
    if (std::find(worlds.begin(), worlds.end(), g.panel) == worlds.end()) worlds.push_back(g.panel);
  }
  data["panels"] = Json::array();
  for (const std::string& world : worlds) {
    std::vector<const Group*> in_world;
    for (const Group& g : groups) {
      if (g.panel == world) in_world.push_back(&g);
    }
    // Legends name only what differs between the groups of a panel.
    std::vector<std::string> varying;
    for (const std::string& axis : AxisNames(groups)) {
      std::set<std::string> values;
      for (const Group* g : in_world) values.insert(ValueOfAxis(*g, axis));
      if (values.size() > 1) varying.push_back(axis);
    }
    std::vector<std::vector<Series>> volume(in_world.size()), coverage(in_world.size());
    double t_end = 0.0;
    for (std::size_t i = 0; i < in_world.size(); ++i) {
      for (const ReportRun* run : in_world[i]->runs) {
        const fs::path csv = run->dir / "timeseries.csv";
        volume[i].push_back(ReadSeries(csv, "t_s", "explored_volume_m3"));
        coverage[i].push_back(ReadSeries(csv, "t_s", "coverage_fraction"));
        if (!volume[i].back().t.empty()) t_end = std::max(t_end, volume[i].back().t.back());
      }
    }
    constexpr int kPoints = 401;
    std::vector<double> grid(kPoints);
    for (int k = 0; k < kPoints; ++k) grid[k] = t_end * k / (kPoints - 1);
    Json panel{{"world", world},
               {"explorable_volume_m3", in_world[0]->runs[0]->summary.value("explorable_volume_m3", 0.0)},
               {"t_s", grid},
               {"groups", Json::array()}};
    for (std::size_t i = 0; i < in_world.size(); ++i) {
      std::string legend;
      for (const std::string& axis : varying) legend += (legend.empty() ? "" : ", ") + ValueOfAxis(*in_world[i], axis);
      if (legend.empty()) legend = in_world[i]->label;
      const Band v = MeanBand(volume[i], grid);
      const Band c = MeanBand(coverage[i], grid);
      const nlohmann::json& summary = in_world[i]->runs[0]->summary;
      const PlotStyle style = StyleOf(summary.value("goal_selector", ""), summary.value("path_planner", ""), legend);
      panel["groups"].push_back({{"label", in_world[i]->label},
                                 {"legend", legend},
                                 {"runs", in_world[i]->runs.size()},
                                 {"colour", style.colour},
                                 {"line_style", style.line_style},
                                 {"explored_mean", v.mean},
                                 {"explored_std", v.std},
                                 {"coverage_mean", c.mean},
                                 {"coverage_std", c.std},
                                 {"planning_ms", PooledPlanningMs(*in_world[i])}});
    }
    data["panels"].push_back(panel);
  }
  data["topdown"] = Json::array();
  for (const Group& g : groups) {
    Json entry{{"label", g.label}, {"world", g.world}, {"run_dir", g.runs[0]->dir.string()}};
    try {
      const TopDown top = TopDownOf(g.runs[0]->dir);
      std::string rows;
      for (const std::uint8_t c : top.cells) rows += static_cast<char>('0' + c);
      std::vector<std::vector<double>> track;
      for (const TopDown::TrackPoint& p : top.trajectory) track.push_back({p.t_s, p.x, p.y});
      entry.update(Json{{"resolution_m", top.resolution_m},
                        {"x0", top.x0},
                        {"y0", top.y0},
                        {"width", top.width},
                        {"height", top.height},
                        {"cells", rows},
                        {"z_band_m", {top.z_min, top.z_max}},
                        {"trajectory", track}});
    } catch (const RuntimeError& e) {
      entry["error"] = e.what();
    }
    data["topdown"].push_back(entry);
  }
  // One scale per world: every map of a world drawn over the same extent, its flights coloured
  // over the same time range.
  std::map<std::string, std::array<double, 5>> scale;  // x0, x1, y0, y1, t_max
  for (const Json& e : data["topdown"]) {
    if (!e.contains("width")) continue;
    const double r = e["resolution_m"], x0 = e["x0"], y0 = e["y0"];
    const double x1 = x0 + r * e["width"].get<double>(), y1 = y0 + r * e["height"].get<double>();
    const double t = e["trajectory"].empty() ? 0.0 : e["trajectory"].back()[0].get<double>();
    const auto [it, first] = scale.try_emplace(e["world"], std::array<double, 5>{x0, x1, y0, y1, t});
    if (!first)
      it->second = {std::min(it->second[0], x0), std::max(it->second[1], x1), std::min(it->second[2], y0),
                    std::max(it->second[3], y1), std::max(it->second[4], t)};
  }
  for (Json& e : data["topdown"]) {
    if (!e.contains("width")) continue;
    const std::array<double, 5>& w = scale.at(e["world"]);
    e["world_extent"] = {w[0], w[1], w[2], w[3]};
    e["world_t_max_s"] = w[4];
  }
  return data;
}

}  // namespace mavex::experiments
