// The figures of a reproduction: what the plotting script (scripts/plot_results.py) is asked
// to draw, and running it on the output directory when a python3 with matplotlib exists.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uavnav/experiments/experiment.hpp"

namespace uavnav::experiments {

// csv/figures.json entries of one experiment: name, csv, title, axis and metric labels.
nlohmann::json figure_index_entries(const ExperimentSpec& spec);

struct PlotRequest {
  std::string out_dir;   // holds csv/, trajectories/, training_curves.csv; gets figures/
  std::string data_dir;  // holds scripts/plot_results.py
  std::string python;    // tried first; then /usr/bin/python3
  std::vector<std::string> expected_figures;  // figures/<name>.png that must exist after
};

struct PlotOutcome {
  int status = 0;            // 0, or kPlotFailedStatus (reproduce.hpp) when figures are missing
  std::string figures_line;  // for the final line: the figures directory, or why there are none
};

// Runs the script (without a shell, so any path is passed as it is) and checks that every
// expected figure was drawn. Without a python3 that has matplotlib, says how to draw them later.
PlotOutcome draw_figures(const PlotRequest& request);

}  // namespace uavnav::experiments
