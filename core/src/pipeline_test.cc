#include "dexwrench/pipeline.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Pipeline, ExtendsMergesObjectsAndOverridesApplyLast) {
  const std::string dir = testing::make_temp_dir("dw-pipeline");
  testing::write_text(dir + "/base.json", R"({"type": "job.x", "contact": {"type": "contact.pcf", "delta_deg": 15}, "batch": 100})");
  testing::write_text(dir + "/p.json", R"({"extends": "base.json", "contact": {"delta_deg": 0}, "list": [1, 2]})");
  const Pipeline p = load_pipeline(dir + "/p.json", {"batch=10", "contact.type=contact.sfc", "list[1]=5", "name=hello"});
  const nlohmann::json& j = *p.json;
  EXPECT_EQ(j["type"], "job.x");
  EXPECT_EQ(j["contact"]["delta_deg"], 0);
  EXPECT_EQ(j["contact"]["type"], "contact.sfc");
  EXPECT_EQ(j["batch"], 10);
  EXPECT_EQ(j["list"][1], 5);
  EXPECT_EQ(j["name"], "hello");
  EXPECT_FALSE(j.contains("extends"));
  EXPECT_EQ(p.base_dir, dir);
}

TEST(Pipeline, MalformedJsonNamesFileLineAndColumn) {
  const std::string dir = testing::make_temp_dir("dw-pipeline");
  testing::write_text(dir + "/bad.json", "{\n  \"a\": 1,\n  \"b\": ]\n}");
  EXPECT_THAT([&] { load_pipeline(dir + "/bad.json"); },
              ThrowsMessage<Error>(HasSubstr("bad.json: malformed JSON at line 3")));
  EXPECT_THAT([&] { load_pipeline(dir + "/missing.json"); },
              ThrowsMessage<Error>(HasSubstr("missing.json: cannot open file")));
  testing::write_text(dir + "/cycle.json", R"({"extends": "cycle.json"})");
  EXPECT_THAT([&] { load_pipeline(dir + "/cycle.json"); }, ThrowsMessage<Error>(HasSubstr("cycle")));
  testing::write_text(dir + "/ok.json", R"({"a": [1]})");
  EXPECT_THAT([&] { load_pipeline(dir + "/ok.json", {"a[3]=1"}); }, ThrowsMessage<Error>(HasSubstr("out of range")));
  EXPECT_THAT([&] { load_pipeline(dir + "/ok.json", {"novalue"}); }, ThrowsMessage<Error>(HasSubstr("KEY=VALUE")));
}

TEST(Pipeline, SizePresetsMergeWhenNamed) {
  const std::string dir = testing::make_temp_dir("dw-pipeline");
  testing::write_text(dir + "/p.json", R"({"cases": 196, "k": {"a": 1}, "cols": [{"n": 1}, {"n": 2}],
      "sizes": {"quick": {"cases": 4, "k": {"b": 2}, "cols": [{}, {"n": 0}]}}})");
  EXPECT_EQ((*load_pipeline(dir + "/p.json").json)["cases"], 196);
  EXPECT_FALSE(load_pipeline(dir + "/p.json").json->contains("sizes"));
  const Pipeline quick = load_pipeline(dir + "/p.json", {"size=quick"});
  EXPECT_EQ((*quick.json)["cases"], 4);
  EXPECT_EQ((*quick.json)["k"]["a"], 1);
  EXPECT_EQ((*quick.json)["k"]["b"], 2);
  EXPECT_EQ((*quick.json)["cols"][0]["n"], 1);
  EXPECT_EQ((*quick.json)["cols"][1]["n"], 0);
  // The command line wins over the preset.
  EXPECT_EQ((*load_pipeline(dir + "/p.json", {"size=quick", "cases=9"}).json)["cases"], 9);
  EXPECT_THAT([&] { load_pipeline(dir + "/p.json", {"size=huge"}); },
              ThrowsMessage<Error>(HasSubstr("size: expected one of the pipeline's sizes ( quick ), got \"huge\"")));
}

TEST(Pipeline, FilePathsAreRelativeToTheFileThatNamesThem) {
  const std::string dir = testing::make_temp_dir("dw-pipeline");
  testing::write_text(dir + "/base/base.json", R"({"object": {"path": "knob.obj"}, "hand_path": "/abs/h.json"})");
  testing::write_text(dir + "/p.json", R"({"extends": "base/base.json", "list": [{"path": "a.stl"}], "output": "results/x"})");
  const nlohmann::json j = *load_pipeline(dir + "/p.json").json;
  EXPECT_EQ(j["object"]["path"], dir + "/base/knob.obj");
  EXPECT_EQ(j["list"][0]["path"], dir + "/a.stl");
  EXPECT_EQ(j["hand_path"], "/abs/h.json");
  EXPECT_EQ(j["output"], "results/x");
}

TEST(Pipeline, NullRemovesAnInheritedKey) {
  const std::string dir = testing::make_temp_dir("dw-pipeline");
  testing::write_text(dir + "/base.json", R"({"optimizer": {"type": "optimizer.greedy_gd", "monotone": true}, "batch": 5, "keep": 1})");
  testing::write_text(dir + "/p.json", R"({"extends": "base.json", "optimizer": {"type": "optimizer.ceres", "monotone": null}, "other": null})");
  const nlohmann::json j = *load_pipeline(dir + "/p.json").json;
  EXPECT_EQ(j["optimizer"], nlohmann::json({{"type", "optimizer.ceres"}}));
  EXPECT_FALSE(j.contains("other"));
  const nlohmann::json k = *load_pipeline(dir + "/base.json", {"optimizer.monotone=null", "keep=null", "gone.deep=null"}).json;
  EXPECT_EQ(k["optimizer"], nlohmann::json({{"type", "optimizer.greedy_gd"}}));
  EXPECT_FALSE(k.contains("keep"));
  EXPECT_FALSE(k.contains("gone"));
  EXPECT_EQ(k["batch"], 5);
  EXPECT_THAT([&] { load_pipeline(dir + "/base.json", {"batch.x=null"}); },
              ThrowsMessage<Error>(HasSubstr("null removes a key of an object")));
}

TEST(Pipeline, ErrorsNameTheFileThatWroteTheKey) {
  const std::string dir = testing::make_temp_dir("dw-pipeline");
  testing::write_text(dir + "/base.json", R"({"optimizer": {"type": "optimizer.greedy_gd", "monotone": true}, "list": [{"a": 1}]})");
  testing::write_text(dir + "/p.json", R"({"extends": "base.json", "optimizer": {"type": "optimizer.ceres"}, "own": 1})");
  const Pipeline p = load_pipeline(dir + "/p.json", {"set_by_cli=2"});
  const std::string top = dir + "/p.json", base = dir + "/base.json";
  EXPECT_EQ(attribute_error(p, top + ": optimizer.monotone: unknown key (expected one of: iterations)"),
            base + ": optimizer.monotone: unknown key (expected one of: iterations) (inherited by " + top +
                " through \"extends\"; a null there removes a key)");
  EXPECT_EQ(attribute_error(p, top + ": list[0].a: expected a string"),
            base + ": list[0].a: expected a string (inherited by " + top + " through \"extends\"; a null there removes a key)");
  // What the pipeline itself wrote, and other messages, stay as they are.
  EXPECT_EQ(attribute_error(p, top + ": own: bad"), top + ": own: bad");
  EXPECT_EQ(attribute_error(p, top + ": optimizer.type: unknown optimizer"), top + ": optimizer.type: unknown optimizer");
  EXPECT_EQ(attribute_error(p, "elsewhere.json: x: bad"), "elsewhere.json: x: bad");
  EXPECT_EQ(attribute_error(p, top + ": set_by_cli: expected a string"),
            top + ": set_by_cli: expected a string (from --set set_by_cli=2)");
}

TEST(Pipeline, ResolvesRelativePaths) {
  EXPECT_EQ(resolve_path("tasks/paper", "../objects/a.obj"), "tasks/objects/a.obj");
  EXPECT_EQ(resolve_path("tasks", "/abs/a.obj"), "/abs/a.obj");
}

}  // namespace
}  // namespace dexwrench
