// `dexwrench view` end to end: the table page, refused inputs (message naming the file, exit 1,
// no page), and the run page opened in headless Chromium, which must report a rendered, non-blank
// WebGL canvas. The screenshot is kept at build/test_artifacts/view_screenshot.png.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <unistd.h>

#include "dexwrench/io.h"
#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using namespace dexwrench::testing;
namespace fs = std::filesystem;

const std::string kTask = std::string(DEXWRENCH_SOURCE_DIR) + "/tasks/box_grasp.json";

#define SKIP_WITHOUT_SYNTHESIS_PLUGINS()                                                               \
  if (!plugin_built("geometry_embree") || !plugin_built("geometry_fcl") || !plugin_built("hand_urdf")) \
  GTEST_SKIP() << "this build has no CPU-only plugins (geometry, penetration, hand loader)"

// A tiny synthesis run (3 poses; 25 iterations, or 100 at the quick size's settings when `converged`)
// into dir/run; empty on failure (with the output).
std::string tiny_run(const std::string& dir, std::string* output, bool converged = false) {
  const auto r = run_cli("run " + kTask + " -q --set batch=3 " +
                         (converged ? "--set size=quick --set optimizer.iterations=100 " : "--set optimizer.iterations=25 ") +
                         "--set gws.metric_samples=2000 --set output=" + dir + "/run");
  *output = r.output;
  return r.exit_code == 0 ? dir + "/run" : "";
}

// Chromium (or Chrome) on PATH or in DEXWRENCH_CHROMIUM; empty when there is none.
std::string find_chromium() {
  if (const char* env = std::getenv("DEXWRENCH_CHROMIUM"); env && *env) return env;
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"}) {
    const auto r = run_command(std::string("command -v ") + name);
    if (r.exit_code == 0 && !r.output.empty()) return r.output.substr(0, r.output.find('\n'));
  }
  return "";
}

// Headless Chromium with software WebGL (SwiftShader), its own profile folder.
std::string chromium_command(const std::string& chromium, const std::string& profile) {
  return "timeout 120 '" + chromium + "' --headless=new --disable-gpu --enable-unsafe-swiftshader "
         "--no-first-run --no-default-browser-check --disable-extensions "
         "--hide-scrollbars --mute-audio --user-data-dir='" + profile + "'" + (geteuid() == 0 ? " --no-sandbox" : "") +
         " --window-size=1280,900 --virtual-time-budget=15000 ";
}

// The value of a data-* attribute of <body> in a DOM dump; empty when absent.
std::string body_attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  const std::regex body("<body[^>]*>");
  if (!std::regex_search(dom, m, body)) return "";
  const std::string tag = m.str();
  if (!std::regex_search(tag, m, std::regex(" " + name + "=\"([^\"]*)\""))) return "";
  return m[1];
}

TEST(ViewCli, TablePageFromAHandMadeTable) {
  const std::string dir = make_temp_dir("dw-view");
  write_text(dir + "/table3.json", R"({"rows": [{"task": "box_grasp", "method": "ours", "ss": 0.9},
    {"task": "box_grasp", "method": "baseline", "ss": 0.4}, {"task": "knob_turn", "method": "ours", "ss": 0.7}]})");
  const auto r = run_cli("view " + dir + "/table3.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("table3.html"));
  const std::string html = read_text(dir + "/table3.html");
  EXPECT_THAT(html, HasSubstr("<svg"));
  EXPECT_THAT(html, HasSubstr("90%"));
  // --out and --metric.
  write_text(dir + "/t.json", R"({"rows": [{"task": "a", "method": "m", "ss": 0.5, "rate": 0.25}]})");
  ASSERT_EQ(run_cli("view --table " + dir + "/t.json --metric rate --out " + dir + "/rate.html").exit_code, 0);
  EXPECT_THAT(read_text(dir + "/rate.html"), HasSubstr("25%"));
}

TEST(ViewCli, BadInputsAreRefusedWithTheFileAndNoPage) {
  const std::string dir = make_temp_dir("dw-view");
  // Not there at all.
  auto r = run_cli("view " + dir + "/nothing");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("nothing: no such run folder or table file"));
  // A folder without summary.json.
  fs::create_directories(dir + "/empty");
  r = run_cli("view " + dir + "/empty");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/empty/view.html"));
  // A bad table.
  write_text(dir + "/bad.json", R"({"rows": [{"task": "a"}]})");
  r = run_cli("view " + dir + "/bad.json");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bad.json: rows[0].method: expected a string"));
  EXPECT_FALSE(fs::exists(dir + "/bad.html"));
}

TEST(ViewCli, BrokenRunFoldersNameTheFile) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string dir = make_temp_dir("dw-view");
  std::string output;
  const std::string run = tiny_run(dir, &output);
  ASSERT_FALSE(run.empty()) << output;
  const auto first = run_cli("view " + run + " --out " + dir + "/ok.html");
  if (first.output.find("no viewer script") != std::string::npos) {
    EXPECT_EQ(first.exit_code, 1);
    GTEST_SKIP() << "this build has no viewer bundle: " << first.output;
  }
  ASSERT_EQ(first.exit_code, 0) << first.output;

  auto r = run_cli("view " + run + " --pose 3");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--pose: expected an index in [0, 2], got 3"));
  // A pose array of the wrong shape, then a missing one.
  write_npy(run + "/epsilon.npy", std::vector<double>{1, 2}, {2});
  r = run_cli("view " + run);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("epsilon.npy: expected shape [3], got [2]"));
  fs::remove(run + "/poses.npy");
  r = run_cli("view " + run);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("poses.npy: missing from the run folder"));
  EXPECT_FALSE(fs::exists(run + "/view.html"));
}

TEST(ViewCli, RunPageRendersInHeadlessChromium) {
  SKIP_WITHOUT_SYNTHESIS_PLUGINS();
  const std::string chromium = find_chromium();
  if (chromium.empty())
    GTEST_SKIP() << "no Chromium found (apt-get install chromium, or set DEXWRENCH_CHROMIUM): the browser test is skipped";
  const std::string dir = make_temp_dir("dw-view");
  std::string output;
  const std::string run = tiny_run(dir, &output, /*converged=*/true);  // fingers on the object
  ASSERT_FALSE(run.empty()) << output;
  // A simulation verdict per pose, as the evaluator will write it.
  write_npy(run + "/sim_success.npy", std::vector<double>{1, 0, 1}, {3});
  const auto view = run_cli("view " + run + " --pose 1");
  if (view.output.find("no viewer script") != std::string::npos)
    GTEST_SKIP() << "this build has no viewer bundle: " << view.output;
  ASSERT_EQ(view.exit_code, 0) << view.output;
  const std::string page = run + "/view.html";
  ASSERT_TRUE(fs::exists(page));
  EXPECT_THAT(read_text(page), ::testing::Not(HasSubstr("src=\"http")));  // nothing from the network

  // The page reports its first frame on <body>.
  const auto dom = run_command(chromium_command(chromium, dir + "/profile") + "--dump-dom 'file://" + page + "'");
  ASSERT_EQ(dom.exit_code, 0) << dom.output.substr(0, 4000);
  EXPECT_EQ(body_attribute(dom.output, "data-error"), "") << "the page failed";
  ASSERT_EQ(body_attribute(dom.output, "data-rendered"), "1") << dom.output.substr(0, 4000);
  const long pixels = std::stol(body_attribute(dom.output, "data-pixels"));
  const long drawn = std::stol(body_attribute(dom.output, "data-nonbackground"));
  EXPECT_GT(pixels, 100000) << "the main canvas is too small";
  EXPECT_GT(drawn, pixels / 50) << "the main canvas is (nearly) blank: " << drawn << " of " << pixels << " pixels drawn";
  EXPECT_GT(std::stol(body_attribute(dom.output, "data-gws-force")), 300) << "the force-space view is blank";
  EXPECT_GT(std::stol(body_attribute(dom.output, "data-gws-torque")), 300) << "the torque-space view is blank";
  EXPECT_EQ(body_attribute(dom.output, "data-poses"), "3");
  EXPECT_THAT(dom.output, HasSubstr("✓ yes"));  // the simulation column
  EXPECT_THAT(dom.output, HasSubstr("✗ no"));
  std::printf("[ view ] first frame at %s ms; %ld of %ld pixels drawn\n",
              body_attribute(dom.output, "data-render-ms").c_str(), drawn, pixels);

  // A screenshot as the test's artifact.
  const std::string artifacts = std::string(DEXWRENCH_BINARY_DIR) + "/test_artifacts";
  fs::create_directories(artifacts);
  const std::string shot = artifacts + "/view_screenshot.png";
  fs::remove(shot);
  const auto s = run_command(chromium_command(chromium, dir + "/profile") + "--screenshot='" + shot + "' 'file://" + page + "'");
  ASSERT_EQ(s.exit_code, 0) << s.output.substr(0, 4000);
  ASSERT_TRUE(fs::exists(shot)) << s.output.substr(0, 4000);
  EXPECT_GT(fs::file_size(shot), 20000u) << "the screenshot looks empty";
}

}  // namespace
}  // namespace dexwrench
