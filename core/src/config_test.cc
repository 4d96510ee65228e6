#include "dexwrench/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dexwrench/error.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::vector<ConfigKey> kKeys = {
    number_key("delta_deg", 15.0, 0.0, 45.0, "relaxation"),
    int_key("samples", 100, 1, 1000000, "K"),
    bool_key("normalize", true, "CPN"),
    string_key("backend", "cpu", {"cpu", "cuda"}, "where"),
    numbers_key("w", {0, 0, 0, 0, 0, 1}, 6, "wrench"),
    required(number_key("mu", 0.5, 0.0, 10.0, "friction")),
    json_key("extra", "anything"),
};

TEST(Config, DefaultsAndValues) {
  const Config c = Config::parse(nlohmann::json::parse(R"({"mu": 0.3, "samples": 7})"), kKeys, "f.json: contact");
  EXPECT_DOUBLE_EQ(c.number("delta_deg"), 15.0);
  EXPECT_EQ(c.integer("samples"), 7);
  EXPECT_TRUE(c.boolean("normalize"));
  EXPECT_EQ(c.string("backend"), "cpu");
  EXPECT_EQ(c.numbers("w").size(), 6u);
  EXPECT_DOUBLE_EQ(c.number("mu"), 0.3);
  EXPECT_TRUE(c.json("extra").is_null());
  EXPECT_EQ(c.where("mu"), "f.json: contact.mu");
}

TEST(Config, ErrorsNameTheJsonPath) {
  const auto parse = [](const char* text) { return Config::parse(nlohmann::json::parse(text), kKeys, "f.json: contact"); };
  EXPECT_THAT([&] { parse(R"({"mu": 0.3, "delta_deg": 60})"); },
              ThrowsMessage<Error>(HasSubstr("f.json: contact.delta_deg: expected a number in [0, 45], got 60")));
  EXPECT_THAT([&] { parse(R"({"mu": 0.3, "samples": 2.5})"); },
              ThrowsMessage<Error>(HasSubstr("contact.samples: expected an integer in [1, 1000000], got 2.5")));
  EXPECT_THAT([&] { parse(R"({"mu": 0.3, "normalize": "yes"})"); },
              ThrowsMessage<Error>(HasSubstr("contact.normalize: expected true or false")));
  EXPECT_THAT([&] { parse(R"({"mu": 0.3, "backend": "tpu"})"); },
              ThrowsMessage<Error>(HasSubstr("one of \"cpu\", \"cuda\"")));
  EXPECT_THAT([&] { parse(R"({"mu": 0.3, "w": [1, 2]})"); },
              ThrowsMessage<Error>(HasSubstr("contact.w: expected an array of 6 numbers")));
  EXPECT_THAT([&] { parse(R"({})"); }, ThrowsMessage<Error>(HasSubstr("contact.mu: missing required key")));
  EXPECT_THAT([&] { parse(R"({"mu": 0.3, "mue": 1})"); },
              ThrowsMessage<Error>(HasSubstr("contact.mue: unknown key (expected one of: delta_deg")));
  EXPECT_THAT([&] { parse(R"([1, 2])"); }, ThrowsMessage<Error>(HasSubstr("f.json: contact: expected a JSON object")));
}

TEST(Config, TopLevelPathsReadNaturally) {
  EXPECT_EQ(child_path("f.json:", "batch"), "f.json: batch");
  EXPECT_EQ(child_path("f.json: energies", "weight"), "f.json: energies.weight");
  EXPECT_EQ(index_path("f.json: energies", 2), "f.json: energies[2]");
  EXPECT_THAT([] { Config::parse(nlohmann::json::parse(R"({"mu": -1})"), kKeys, "f.json:"); },
              ThrowsMessage<Error>(HasSubstr("f.json: mu: expected a number in [0, 10], got -1")));
}

TEST(Config, NestedObjectKeysAreCheckedWithTheirPath) {
  const std::vector<ConfigKey> keys = {
      required(object_key("task", {required(numbers_key("w", {}, 6, "")), number_key("mu", 0.5, 0, 10, "")}, "")),
      object_key("gws", {int_key("samples", 100, 1, 1000, "")}, "")};
  const Config c = Config::parse(nlohmann::json::parse(R"({"task": {"w": [0, 0, 1, 0, 0, 0]}})"), keys, "f.json:");
  EXPECT_EQ(c.object("task").number("mu"), 0.5);
  EXPECT_EQ(c.object("task").numbers("w")[2], 1);
  EXPECT_EQ(c.object("gws").integer("samples"), 100);  // absent: every default
  EXPECT_TRUE(c.json("gws").is_null());
  EXPECT_EQ(c.json("task")["w"].size(), 6u);  // as written, for the run's settings
  EXPECT_EQ(c.object("task").where("mu"), "f.json: task.mu");
  EXPECT_THAT([&] { Config::parse(nlohmann::json::parse(R"({"task": {"w": [1], "mu": 1}})"), keys, "f.json:"); },
              ThrowsMessage<Error>(HasSubstr("f.json: task.w: expected an array of 6 numbers, got [1]")));
  EXPECT_THAT([&] { Config::parse(nlohmann::json::parse(R"({"task": {"w": [0,0,1,0,0,0], "nu": 1}})"), keys, "f.json:"); },
              ThrowsMessage<Error>(HasSubstr("f.json: task.nu: unknown key (expected one of: w mu)")));
  EXPECT_THAT([&] { Config::parse(nlohmann::json::parse(R"({"gws": {}})"), keys, "f.json:"); },
              ThrowsMessage<Error>(HasSubstr("f.json: task: missing required key")));
  EXPECT_THAT([&] { Config::parse(nlohmann::json::parse(R"({"task": 3})"), keys, "f.json:"); },
              ThrowsMessage<Error>(HasSubstr("f.json: task: expected a JSON object, got 3")));
  EXPECT_EQ(describe_default(keys[0]), "required");
  EXPECT_EQ(describe_default(keys[1]), "{}");
  // A required json key is enforced too.
  EXPECT_THAT([] { Config::parse(nlohmann::json::object(), {required(json_key("hand", ""))}, "f.json:"); },
              ThrowsMessage<Error>(HasSubstr("f.json: hand: missing required key")));
  EXPECT_EQ(describe_default(required(json_key("hand", ""))), "required");
  EXPECT_EQ(describe_default(json_key("hand", "")), "optional");
}

TEST(Config, DescribesKeysForListings) {
  EXPECT_EQ(describe_range(kKeys[0]), "in [0, 45]");
  EXPECT_EQ(describe_default(kKeys[0]), "15");
  EXPECT_EQ(describe_default(kKeys[5]), "required");
  EXPECT_EQ(describe_range(number_key("x", 1, 0, INFINITY, "")), ">= 0");
}

}  // namespace
}  // namespace dexwrench
