// The figures of a reproduction (plotting.hpp).
#include "uavnav/experiments/plotting.hpp"

#include <cstdio>
#include <filesystem>

#include "uavnav/core/process.hpp"
#include "uavnav/experiments/reproduce.hpp"

namespace uavnav::experiments {

namespace fs = std::filesystem;

nlohmann::json figure_index_entries(const ExperimentSpec& spec) {
  nlohmann::json entries = nlohmann::json::array();
  for (std::size_t m = 0; m < spec.figures.size(); ++m) {
    entries.push_back(
        {{"name", spec.figures[m]},
         {"csv", spec.figures[m] + ".csv"},
         {"title", spec.title},
         {"xlabel", spec.axis_label},
         {"ylabel", spec.metric_labels.empty() ? spec.metrics[m] : spec.metric_labels[m]},
         {"metric", spec.metrics[m]}});
  }
  return entries;
}

PlotOutcome draw_figures(const PlotRequest& request) {
  const fs::path out(request.out_dir);
  const std::string script = (fs::path(request.data_dir) / "scripts" / "plot_results.py").string();
  // The first interpreter that has matplotlib: the user's python3, then Debian's, which
  // scripts/bootstrap.sh provides with python3-matplotlib.
  std::string python;
  for (const std::string& candidate : {request.python, std::string("/usr/bin/python3")}) {
    if (run_process({candidate, "-c", "import matplotlib"}, /*quiet=*/true) == 0) {
      python = candidate;
      break;
    }
  }
  if (python.empty()) {
    std::fprintf(stderr,
                 "uavnav reproduce: python3 with matplotlib was not found, so no figures were "
                 "drawn. Install it (scripts/bootstrap.sh, or apt-get install "
                 "python3-matplotlib), then run: %s %s %s\n",
                 request.python.c_str(), script.c_str(), request.out_dir.c_str());
    return {0, "not drawn (no python3 with matplotlib)"};
  }
  const int plotted = run_process({python, script, request.out_dir});
  std::vector<std::string> missing;
  for (const auto& name : request.expected_figures) {
    std::error_code ec;
    if (!fs::exists(out / "figures" / (name + ".png"), ec)) missing.push_back(name);
  }
  if (plotted == 0 && missing.empty()) return {0, (out / "figures").string()};
  std::string names;
  for (const auto& m : missing) names += (names.empty() ? "" : ", ") + m;
  std::fprintf(stderr,
               "uavnav reproduce: the plotting script failed (status %d); rerun: %s %s %s\n",
               plotted, python.c_str(), script.c_str(), request.out_dir.c_str());
  return {kPlotFailedStatus,
          "FAILED (missing: " + (names.empty() ? std::string("none") : names) + ")"};
}

}  // namespace uavnav::experiments
