// The table page: success per task and method as a grouped bar chart, then the rows.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/pipeline.h"
#include "html.h"
#include "svg_plot.h"
#include "viewer.h"

namespace dexwrench::viewer {
namespace {

const char kTableStyle[] = R"css(
body{font:14px/1.4 system-ui,-apple-system,"Segoe UI",sans-serif;margin:20px 28px;color:#1d2430;background:#fafbfc}
h1{font-size:20px;margin:0 0 4px}.sub{color:#5b6676;margin-bottom:14px}
.plot{background:#fff;border:1px solid #dde2e8;border-radius:6px}
.plot text{font-size:12px;fill:#3a4452}.plot .plot-title{font-size:14px;font-weight:600;fill:#1d2430}
.plot .grid{stroke:#e6e9ee}.plot .frame{fill:none;stroke:#b9c1cc}.plot .baseline{stroke:#6b7685}
.plot .bar-label{font-size:11px}.plot .group-label{font-weight:600}
table{border-collapse:collapse;margin-top:16px;background:#fff}
th,td{border:1px solid #dde2e8;padding:4px 10px;text-align:left}th{background:#eef1f5}
td.num{text-align:right;font-variant-numeric:tabular-nums}
)css";

std::string cell_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return format_number(v.get<double>(), 4);
  return v.dump();
}

// The rows' tasks and methods in order of first appearance, one value per (task, method),
// the table's columns (task, method, the metric, then every other key in order) and the
// largest value.
struct TableRows {
  std::vector<std::string> tasks, methods, columns;
  std::map<std::pair<std::string, std::string>, std::pair<double, std::size_t>> values;  // value, row
  double max_value = 0;
};

TableRows read_rows(const std::string& path, const nlohmann::json& rows, const std::string& metric) {
  TableRows t;
  t.columns = {"task", "method", metric};
  auto &tasks = t.tasks, &methods = t.methods, &columns = t.columns;
  auto& values = t.values;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string at = path + ": rows[" + std::to_string(i) + "]";
    const nlohmann::json& row = rows[i];
    if (!row.is_object()) throw Error(at + ": expected an object");
    for (const char* key : {"task", "method"})
      if (!row.contains(key) || !row[key].is_string())
        throw Error(at + "." + key + ": expected a string" + (row.contains(key) ? ", got " + row[key].dump() : ""));
    if (!row.contains(metric)) throw Error(at + "." + metric + ": missing");
    const nlohmann::json& v = row[metric];
    if (!v.is_null() && (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0))
      throw Error(at + "." + metric + ": expected a number >= 0 (or null), got " + v.dump());
    const std::string task = row["task"], method = row["method"];
    if (std::find(tasks.begin(), tasks.end(), task) == tasks.end()) tasks.push_back(task);
    if (std::find(methods.begin(), methods.end(), method) == methods.end()) methods.push_back(method);
    for (const auto& item : row.items())
      if (std::find(columns.begin(), columns.end(), item.key()) == columns.end()) columns.push_back(item.key());
    const auto key = std::make_pair(task, method);
    if (values.count(key))
      throw Error(at + ": task '" + task + "' and method '" + method + "' already appear in rows[" +
                  std::to_string(values[key].second) + "]");
    const double value = v.is_null() ? std::nan("") : v.get<double>();
    values[key] = {value, i};
    if (std::isfinite(value)) t.max_value = std::max(t.max_value, value);
  }

  return t;
}

// A paper's figures beside ours, where the table has them ({"paper": {method: {metric: [per task]}}},
// tasks in the order of the rows), drawn lighter in the method's colour, each right after its
// method's series. Returns how many were added; raises max_value to theirs.
std::size_t add_paper_series(const nlohmann::json& doc, const std::vector<std::string>& tasks,
                             const std::vector<std::string>& methods, const std::string& metric, BarChart& chart,
                             double& max_value) {
  std::size_t paper_series = 0;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    chart.colors.push_back(static_cast<int>(m));
    chart.faded.push_back(false);
  }
  if (doc.contains("paper") && doc["paper"].is_object())
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const nlohmann::json& p = doc["paper"].value(methods[m], nlohmann::json::object());
      if (!p.is_object() || !p.contains(metric) || !p[metric].is_array()) continue;
      const nlohmann::json& per_task = p[metric];
      std::vector<double> series;
      for (std::size_t t = 0; t < tasks.size(); ++t) {
        const bool ok = t < per_task.size() && per_task[t].is_number();
        series.push_back(ok ? per_task[t].get<double>() : std::nan(""));
        if (ok) max_value = std::max(max_value, per_task[t].get<double>());
      }
      chart.series.push_back(methods[m] + " (paper)");
      chart.values.push_back(series);
      chart.colors.push_back(static_cast<int>(m));
      chart.faded.push_back(true);
      ++paper_series;
    }
  // Each paper series right after its method's.
  if (paper_series) {
    std::vector<std::size_t> order;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      order.push_back(m);
      for (std::size_t j = methods.size(); j < chart.series.size(); ++j)
        if (chart.colors[j] == static_cast<int>(m)) order.push_back(j);
    }
    BarChart sorted = chart;
    for (std::size_t i = 0; i < order.size(); ++i) {
      sorted.series[i] = chart.series[order[i]];
      sorted.values[i] = chart.values[order[i]];
      sorted.colors[i] = chart.colors[order[i]];
      sorted.faded[i] = chart.faded[order[i]];
    }
    chart = sorted;
  }
  return paper_series;
}

}  // namespace

Page table_page(const std::string& path, const TablePageOptions& options) {
  const nlohmann::json doc = read_json_file(path);
  if (!doc.is_object() || !doc.contains("rows"))
    throw Error(path + ": expected an object {\"rows\": [{\"task\": ..., \"method\": ..., \"" + options.metric +
                "\": ...}, ...]}");
  const nlohmann::json& rows = doc["rows"];
  if (!rows.is_array() || rows.empty()) throw Error(path + ": rows: expected a non-empty array of rows");

  const TableRows t = read_rows(path, rows, options.metric);
  const std::vector<std::string>& tasks = t.tasks, &methods = t.methods, &columns = t.columns;
  double max_value = t.max_value;

  // Fractions in [0, 1] or percentages in [0, 100].
  BarChart chart;
  const std::string title = doc.contains("title") && doc["title"].is_string()
                                ? doc["title"].get<std::string>()
                                : std::filesystem::path(path).filename().string();
  chart.title = title + ": " + options.metric + " per task and method";
  chart.groups = tasks;
  chart.series = methods;
  chart.width = std::max(560, static_cast<int>(200 + tasks.size() * std::max<std::size_t>(2, methods.size()) * 34));
  for (const auto& method : methods) {
    std::vector<double> series;
    for (const auto& task : tasks) {
      const auto found = t.values.find({task, method});
      series.push_back(found == t.values.end() ? std::nan("") : found->second.first);
    }
    chart.values.push_back(series);
  }
  const std::size_t paper_series = add_paper_series(doc, tasks, methods, options.metric, chart, max_value);
  chart.percent = max_value <= 100;
  chart.y_max = max_value <= 1 ? 1.0 : (max_value <= 100 ? 100.0 : max_value * 1.1);
  chart.y_label = options.metric + (chart.percent ? " (success rate)" : "");
  chart.width = std::max(chart.width, static_cast<int>(200 + tasks.size() * chart.series.size() * 30));

  std::string html = "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>dexwrench view: " +
                     html_escape(title) + "</title><style>" + kTableStyle + "</style></head>\n<body data-rendered=\"1\">";
  html += "<h1>" + html_escape(title) + "</h1><div class=\"sub\">" + std::to_string(tasks.size()) + " tasks, " +
          std::to_string(methods.size()) + " methods, " + std::to_string(rows.size()) + " rows" +
          (paper_series ? ", the paper's figures lighter beside ours" : "") + "; " +
          (chart.y_max == 1.0 ? "values are fractions (shown as %)" : chart.percent ? "values are percentages" : "values") +
          "; source: " + html_escape(path) + "</div>\n";
  html += bar_chart_svg(chart) + "\n<table><thead><tr>";
  for (const auto& c : columns) html += "<th>" + html_escape(c) + "</th>";
  html += "</tr></thead><tbody>";
  for (const auto& row : rows) {
    html += "<tr>";
    for (const auto& c : columns) {
      const bool has = row.contains(c);
      html += std::string("<td") + (has && row[c].is_number() ? " class=\"num\"" : "") + ">" +
              (has ? html_escape(cell_text(row[c])) : "") + "</td>";
    }
    html += "</tr>";
  }
  html += "</tbody></table>\n</body></html>\n";
  return {html, "bar chart of " + options.metric + ": " + std::to_string(tasks.size()) + " tasks x " +
                    std::to_string(methods.size()) + " methods"};
}

}  // namespace dexwrench::viewer
