// Static SVG charts for the viewer pages: a line plot (energy per iteration) and a grouped
// bar chart (success rate per task and method). Plain markup, no script.
#pragma once

#include <string>
#include <vector>

namespace dexwrench::viewer {

struct LineSeries {
  std::string label;
  std::string color;           // CSS colour
  std::vector<double> values;  // y at x = 0, 1, 2, ...
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<LineSeries> series;
  int width = 520, height = 260;
  double x0 = 0;      // x of values[0] (x = x0 + index * x_step)
  double x_step = 1;
  // "auto": logarithmic when every value is > 0 and they span more than 50x; else linear.
  std::string y_scale = "auto";
};

// An <svg> element; an empty series draws "no data".
std::string line_plot_svg(const LinePlot& plot);

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> groups;              // x categories (tasks)
  std::vector<std::string> series;              // bars within a group (methods)
  std::vector<std::vector<double>> values;      // [series][group]; NaN: no bar
  std::vector<int> colors;                      // [series] palette index (default: the series index)
  std::vector<bool> faded;                      // [series] drawn lighter (e.g. a paper's figures)
  double y_max = 1.0;                           // the axis runs 0..y_max
  bool percent = true;                          // label values as percentages of y_max
  int width = 760, height = 340;
};

std::string bar_chart_svg(const BarChart& chart);

// "Nice" axis ticks covering [lo, hi] (about `count` of them).
std::vector<double> nice_ticks(double lo, double hi, int count = 5);

// The colour-blind-safe palette of the pages (Okabe-Ito), cycled.
std::string palette_color(int i);

}  // namespace dexwrench::viewer
