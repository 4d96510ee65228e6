// The viewer's building blocks: .npy reading, base64, script-safe JSON, SVG charts, and the
// table page (a hand-made table in the evaluator's schema).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "html.h"
#include "npy_read.h"
#include "svg_plot.h"
#include "test_util.h"
#include "viewer.h"

namespace dexwrench::viewer {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(ViewerNpy, ReadsWhatWriteNpyWrites) {
  const std::string dir = testing::make_temp_dir("dw-view");
  write_npy(dir + "/f.npy", std::vector<float>{1, 2, 3, 4, 5, 6}, {2, 3});
  write_npy(dir + "/d.npy", std::vector<double>{0.5, -1e-9}, {2});
  const NpyArray f = read_npy(dir + "/f.npy");
  EXPECT_EQ(f.shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(f.values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  const NpyArray d = read_npy(dir + "/d.npy");
  EXPECT_EQ(d.shape, (std::vector<std::int64_t>{2}));
  EXPECT_EQ(d.values, (std::vector<double>{0.5, -1e-9}));
}

TEST(ViewerNpy, ReadsBoolsAndIntegersAsNumPyWritesThem) {
  const std::string dir = testing::make_temp_dir("dw-view");
  // numpy.save(..., numpy.array([True, False, True])): version 1, header padded to 128 bytes.
  std::string header = "{'descr': '|b1', 'fortran_order': False, 'shape': (3,), }";
  header.resize(128 - 10 - 1, ' ');
  header += '\n';
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8) + char(header.size()) + char(0) + header + std::string("\x01\x00\x01", 3);
  testing::write_text(dir + "/b.npy", bytes);
  EXPECT_EQ(read_npy(dir + "/b.npy").values, (std::vector<double>{1, 0, 1}));
  std::string h8 = "{'descr': '<i8', 'fortran_order': False, 'shape': (2,), }";
  h8.resize(117, ' ');
  h8 += '\n';
  const std::int64_t v[2] = {-3, 7};
  testing::write_text(dir + "/i.npy", std::string("\x93NUMPY\x01\x00", 8) + char(h8.size()) + char(0) + h8 +
                                          std::string(reinterpret_cast<const char*>(v), sizeof v));
  EXPECT_EQ(read_npy(dir + "/i.npy").values, (std::vector<double>{-3, 7}));
}

TEST(ViewerNpy, RefusesBadFilesNamingThem) {
  const std::string dir = testing::make_temp_dir("dw-view");
  EXPECT_THAT([&] { read_npy(dir + "/missing.npy"); }, ThrowsMessage<Error>(HasSubstr("missing.npy: cannot open")));
  testing::write_text(dir + "/text.npy", "hello world, not numpy");
  EXPECT_THAT([&] { read_npy(dir + "/text.npy"); }, ThrowsMessage<Error>(HasSubstr("text.npy: not a .npy file")));
  write_npy(dir + "/short.npy", std::vector<double>(10, 1.0), {10});
  std::string bytes = testing::read_text(dir + "/short.npy");
  testing::write_text(dir + "/short.npy", bytes.substr(0, bytes.size() - 8));
  EXPECT_THAT([&] { read_npy(dir + "/short.npy"); }, ThrowsMessage<Error>(HasSubstr("short.npy: truncated data")));
  std::string fortran = "{'descr': '<f8', 'fortran_order': True, 'shape': (1,), }";
  fortran.resize(117, ' ');
  fortran += '\n';
  testing::write_text(dir + "/f.npy", std::string("\x93NUMPY\x01\x00", 8) + char(fortran.size()) + char(0) + fortran +
                                          std::string(8, '\0'));
  EXPECT_THAT([&] { read_npy(dir + "/f.npy"); }, ThrowsMessage<Error>(HasSubstr("Fortran-order")));
}

TEST(ViewerHtml, Base64AndEscaping) {
  EXPECT_EQ(base64("", 0), "");
  EXPECT_EQ(base64("f", 1), "Zg==");
  EXPECT_EQ(base64("fo", 2), "Zm8=");
  EXPECT_EQ(base64("foobar", 6), "Zm9vYmFy");
  EXPECT_EQ(base64_floats({1.0f}), "AACAPw==");  // 0x3f800000 little-endian
  EXPECT_EQ(html_escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
  const std::string json = nlohmann::json{{"name", "</script><b>"}}.dump();
  const std::string safe = script_safe_json(json);
  EXPECT_THAT(safe, Not(HasSubstr("</")));
  EXPECT_EQ(nlohmann::json::parse(safe)["name"], "</script><b>");
}

TEST(ViewerSvg, TicksCoverTheRange) {
  const auto t = nice_ticks(-80, 16880, 5);
  ASSERT_GE(t.size(), 3u);
  EXPECT_LE(t.front(), -80);
  EXPECT_GE(t.back(), 16880);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 5000);
  const auto u = nice_ticks(0, 1, 5);
  EXPECT_DOUBLE_EQ(u.front(), 0);
  EXPECT_DOUBLE_EQ(u.back(), 1);
}

TEST(ViewerSvg, LinePlotDrawsEachSeriesAndSaysWhenEmpty) {
  LinePlot plot{"energy", "iteration", "E", {{"total", "#000", {3, 2, 1.5, 1.2}}}};
  const std::string svg = line_plot_svg(plot);
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_EQ(count_of(svg, "<polyline"), 1);
  EXPECT_EQ(count_of(line_plot_svg({"empty", "x", "y", {}}), "no data"), 1);
  // Positive values spanning decades switch to a log axis.
  LinePlot wide{"energy", "iteration", "E", {{"total", "#000", {1e4, 1e2, 1, 0.5}}}};
  EXPECT_THAT(line_plot_svg(wide), HasSubstr("E (log)"));
}

TEST(ViewerTable, BarChartPerTaskAndMethodFromAHandMadeTable) {
  const std::string dir = testing::make_temp_dir("dw-view");
  testing::write_text(dir + "/table3.json", R"({"title": "Table III", "rows": [
    {"task": "box_grasp", "method": "ours", "ss": 0.8, "poses": 100},
    {"task": "box_grasp", "method": "baseline", "ss": 0.55},
    {"task": "knob_turn", "method": "ours", "ss": 0.62},
    {"task": "knob_turn", "method": "baseline", "ss": null},
    {"task": "push_<button>", "method": "ours", "ss": 1}]})");
  const Page page = table_page(dir + "/table3.json", {});
  EXPECT_EQ(count_of(page.html, "class=\"bar\""), 4);  // the null value draws no bar
  for (const char* s : {"box_grasp", "knob_turn", "push_&lt;button&gt;", "ours", "baseline", "80%", "55%", "Table III",
                        "<th>poses</th>"})
    EXPECT_THAT(page.html, HasSubstr(s));
  EXPECT_THAT(page.html, Not(HasSubstr("<script")));  // no script needed
  EXPECT_THAT(page.description, HasSubstr("3 tasks x 2 methods"));
  // The paper's figures, where the table has them, beside ours (lighter).
  testing::write_text(dir + "/paper.json", R"({"rows": [{"task": "a", "method": "ours", "ss": 40}, {"task": "b", "method": "ours", "ss": 60}],
    "paper": {"ours": {"ss": [55, 70], "average": 62.5}}})");
  const std::string with_paper = table_page(dir + "/paper.json", {}).html;
  EXPECT_EQ(count_of(with_paper, "class=\"bar\""), 4);
  EXPECT_EQ(count_of(with_paper, "fill-opacity=\"0.4\""), 3);  // two bars and the legend swatch
  EXPECT_THAT(with_paper, HasSubstr("ours (paper)"));
  EXPECT_THAT(with_paper, HasSubstr("70%"));
  // Percentages are taken as such.
  testing::write_text(dir + "/pct.json", R"({"rows": [{"task": "a", "method": "m", "ss": 45}]})");
  EXPECT_THAT(table_page(dir + "/pct.json", {}).html, HasSubstr("45%"));
}

TEST(ViewerTable, BadTablesNameTheFileAndThePath) {
  const std::string dir = testing::make_temp_dir("dw-view");
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"[1, 2]", "t.json: expected an object {\"rows\""},
      {R"({"rows": []})", "t.json: rows: expected a non-empty array"},
      {R"({"rows": [{"task": "a", "method": "m", "ss": 0.5}, {"task": 3, "method": "m", "ss": 1}]})",
       "t.json: rows[1].task: expected a string, got 3"},
      {R"({"rows": [{"task": "a", "method": "m"}]})", "t.json: rows[0].ss: missing"},
      {R"({"rows": [{"task": "a", "method": "m", "ss": "high"}]})", "t.json: rows[0].ss: expected a number >= 0"},
      {R"({"rows": [{"task": "a", "method": "m", "ss": 1}, {"task": "a", "method": "m", "ss": 0}]})",
       "t.json: rows[1]: task 'a' and method 'm' already appear in rows[0]"},
      {R"({"rows": [)", "t.json"},
  };
  for (const Case& c : cases) {
    testing::write_text(dir + "/t.json", c.text);
    EXPECT_THAT([&] { table_page(dir + "/t.json", {}); }, ThrowsMessage<Error>(HasSubstr(c.message))) << c.text;
  }
}

}  // namespace
}  // namespace dexwrench::viewer
