#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "html.h"

namespace dexwrench::viewer {
namespace {

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

std::string tick_label(double v) {
  if (v == 0) return "0";
  const double a = std::abs(v);
  if (a >= 1e5 || a < 1e-3) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.0e", v);
    return buffer;
  }
  return format_number(v, 4);
}

std::string text(double x, double y, const std::string& s, const std::string& extra = "") {
  return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" " + extra + ">" + html_escape(s) + "</text>";
}

}  // namespace

std::string palette_color(int i) {
  static const char* kColors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000"};
  return kColors[((i % 8) + 8) % 8];
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!(hi > lo)) {
    const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::floor(lo / step) * step; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  if (ticks.empty() || ticks.front() > lo) ticks.insert(ticks.begin(), ticks.front() - step);
  if (ticks.back() < hi) ticks.push_back(ticks.back() + step);
  return ticks;
}

std::string line_plot_svg(const LinePlot& plot) {
  const double W = plot.width, H = plot.height, left = 64, right = 14, top = 28, bottom = 40;
  const double pw = W - left - right, ph = H - top - bottom;
  std::string s = "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + num(W) + " " + num(H) +
                  "\" width=\"" + num(W) + "\" height=\"" + num(H) + "\" role=\"img\">";
  s += text(left, 16, plot.title, "class=\"plot-title\"");

  // Ranges over every finite value.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::size_t n = 0;
  for (const auto& series : plot.series) {
    n = std::max(n, series.values.size());
    for (double v : series.values)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (n == 0 || !std::isfinite(lo)) {
    s += text(left + pw / 2, top + ph / 2, "no data", "text-anchor=\"middle\" class=\"plot-note\"");
    return s + "</svg>";
  }
  const bool log = plot.y_scale == "log" || (plot.y_scale == "auto" && lo > 0 && hi / lo > 50);
  auto fy = [&](double v) { return log ? std::log10(v) : v; };
  std::vector<double> ticks;
  if (log) {
    for (double e = std::floor(std::log10(lo)); e <= std::ceil(std::log10(hi)); ++e) ticks.push_back(e);
  } else {
    ticks = nice_ticks(lo, hi, 5);
  }
  const double y0 = ticks.front(), y1 = ticks.back();
  const double x1 = std::max<double>(1, n - 1) * plot.x_step;
  auto px = [&](double x) { return left + pw * x / x1; };  // x: index from values[0]
  auto py = [&](double y) { return top + ph * (1 - (y - y0) / (y1 - y0)); };

  // Axes, grid and ticks.
  s += "<g class=\"axis\">";
  for (double t : ticks) {
    s += "<line x1=\"" + num(left) + "\" x2=\"" + num(left + pw) + "\" y1=\"" + num(py(t)) + "\" y2=\"" + num(py(t)) +
         "\" class=\"grid\"/>";
    s += text(left - 6, py(t) + 4, log ? tick_label(std::pow(10.0, t)) : tick_label(t), "text-anchor=\"end\"");
  }
  for (double t : nice_ticks(plot.x0, plot.x0 + x1, 6)) {
    if (t < plot.x0 || t > plot.x0 + x1) continue;
    const double x = px(t - plot.x0);
    s += "<line x1=\"" + num(x) + "\" x2=\"" + num(x) + "\" y1=\"" + num(top + ph) + "\" y2=\"" +
         num(top + ph + 4) + "\"/>";
    s += text(x, top + ph + 16, tick_label(t), "text-anchor=\"middle\"");
  }
  s += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(pw) + "\" height=\"" + num(ph) +
       "\" class=\"frame\"/>";
  s += text(left + pw / 2, H - 6, plot.x_label, "text-anchor=\"middle\"");
  s += text(14, top + ph / 2, plot.y_label + (log ? " (log)" : ""),
            "text-anchor=\"middle\" transform=\"rotate(-90 14 " + num(top + ph / 2) + ")\"");
  s += "</g>";

  // One polyline per series, broken at non-finite values.
  for (const auto& series : plot.series) {
    std::string points;
    auto flush = [&] {
      if (!points.empty())
        s += "<polyline fill=\"none\" stroke=\"" + series.color + "\" stroke-width=\"1.8\" points=\"" + points + "\"/>";
      points.clear();
    };
    for (std::size_t i = 0; i < series.values.size(); ++i) {
      const double v = series.values[i];
      if (!std::isfinite(v) || (log && v <= 0)) {
        flush();
        continue;
      }
      points += num(px(static_cast<double>(i) * plot.x_step)) + "," + num(py(fy(v))) + " ";
    }
    flush();
  }
  // Legend (only with several series).
  if (plot.series.size() > 1)
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
      const double y = top + 12 + 14 * i;
      s += "<rect x=\"" + num(left + pw - 150) + "\" y=\"" + num(y - 8) + "\" width=\"10\" height=\"10\" fill=\"" +
           plot.series[i].color + "\"/>";
      s += text(left + pw - 136, y + 1, plot.series[i].label);
    }
  return s + "</svg>";
}

std::string bar_chart_svg(const BarChart& c) {
  const double legend_w = 170;
  const double W = c.width, H = c.height, left = 56, right = 14 + legend_w, top = 30, bottom = 36;
  const double pw = W - left - right, ph = H - top - bottom;
  std::string s = "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " + num(W) + " " + num(H) +
                  "\" width=\"" + num(W) + "\" height=\"" + num(H) + "\" role=\"img\">";
  s += text(left, 18, c.title, "class=\"plot-title\"");
  const std::vector<double> ticks = nice_ticks(0, c.y_max, 5);
  const double y1 = ticks.back();
  auto py = [&](double v) { return top + ph * (1 - v / y1); };
  s += "<g class=\"axis\">";
  for (double t : ticks) {
    if (t < 0) continue;
    s += "<line x1=\"" + num(left) + "\" x2=\"" + num(left + pw) + "\" y1=\"" + num(py(t)) + "\" y2=\"" +
         num(py(t)) + "\" class=\"grid\"/>";
    s += text(left - 6, py(t) + 4, c.percent ? format_number(100 * t / c.y_max, 3) + "%" : tick_label(t),
              "text-anchor=\"end\"");
  }
  s += text(14, top + ph / 2, c.y_label, "text-anchor=\"middle\" transform=\"rotate(-90 14 " + num(top + ph / 2) + ")\"");
  s += "</g>";

  auto color_of = [&](std::size_t m) { return palette_color(m < c.colors.size() ? c.colors[m] : static_cast<int>(m)); };
  auto fade_of = [&](std::size_t m) {
    return m < c.faded.size() && c.faded[m] ? std::string(" fill-opacity=\"0.4\" stroke=\"") + color_of(m) + "\"" : std::string();
  };
  // Bars: one slot per group, bars side by side inside it.
  const double G = std::max<std::size_t>(1, c.groups.size()), M = std::max<std::size_t>(1, c.series.size());
  const double slot = pw / G, bar = std::min(40.0, slot * 0.8 / M);
  for (std::size_t g = 0; g < c.groups.size(); ++g) {
    const double x0 = left + slot * g + (slot - bar * M) / 2;
    for (std::size_t m = 0; m < c.series.size(); ++m) {
      const double v = g < c.values[m].size() ? c.values[m][g] : std::nan("");
      if (!std::isfinite(v)) continue;
      const double x = x0 + bar * m, y = py(std::clamp(v, 0.0, y1));
      const std::string label = c.percent ? format_number(100 * v / c.y_max, 3) + "%" : format_number(v, 3);
      s += "<rect class=\"bar\" x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(bar - 2) + "\" height=\"" +
           num(top + ph - y) + "\" fill=\"" + color_of(m) + "\"" + fade_of(m) + "><title>" +
           html_escape(c.groups[g] + " / " + c.series[m] + ": " + label) + "</title></rect>";
      s += text(x + (bar - 2) / 2, y - 3, label, "text-anchor=\"middle\" class=\"bar-label\"");
    }
    s += text(left + slot * (g + 0.5), top + ph + 16, c.groups[g], "text-anchor=\"middle\" class=\"group-label\"");
  }
  s += "<line x1=\"" + num(left) + "\" x2=\"" + num(left + pw) + "\" y1=\"" + num(top + ph) + "\" y2=\"" +
       num(top + ph) + "\" class=\"baseline\"/>";
  // Legend of the series.
  for (std::size_t m = 0; m < c.series.size(); ++m) {
    const double y = top + 8 + 18 * m;
    s += "<rect x=\"" + num(W - legend_w) + "\" y=\"" + num(y - 10) + "\" width=\"12\" height=\"12\" fill=\"" +
         color_of(m) + "\"" + fade_of(m) + "/>";
    s += text(W - legend_w + 18, y, c.series[m], "class=\"legend-label\"");
  }
  return s + "</svg>";
}

}  // namespace dexwrench::viewer
