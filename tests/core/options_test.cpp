// The option codec every face reads the modules' options through: types, ranges, unknown keys,
// NaN and infinities refused by the option's name as each face spells it.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>

#include "formwerk/core/core_options.h"
#include "formwerk/core/error.h"
#include "formwerk/core/options.h"

using namespace formwerk;

namespace {

OptionSchema example() {
  OptionSchema s("example");
  s.number("woodError", 0.5).range(0, 1).describe("the wood's error");
  s.integer("budget", 0).range(0, 100).in("triangles").describe("a budget");
  s.boolean("occlusion", true).describe("no occlusion");
  s.choice("mode", "alpha", {"alpha", "poly"}).describe("the mode");
  s.numbers("levels", {0.1, 0.2}).range(0, 1).open_min().count(1, 3).describe("the levels");
  return s;
}

// Text options (the faces' JSON); the schema also takes a parsed object.
OptionValues parse(const OptionSchema& s, const std::string& json, OptionFace face = OptionFace::api) { return s.parse(json, face); }

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Options, DefaultsAndGivenValues) {
  const OptionSchema s = example();
  const OptionValues d = parse(s, "");
  EXPECT_DOUBLE_EQ(d.number("woodError"), 0.5);
  EXPECT_FALSE(d.given("woodError"));
  EXPECT_TRUE(d.boolean("occlusion"));
  EXPECT_EQ(d.text("mode"), "alpha");
  EXPECT_EQ(d.numbers("levels").size(), 2u);
  const OptionValues v = parse(s, R"({"woodError": 0.25, "budget": 7, "occlusion": false, "mode": "poly", "levels": [0.3]})");
  EXPECT_DOUBLE_EQ(v.number("woodError"), 0.25);
  EXPECT_TRUE(v.given("woodError"));
  EXPECT_EQ(v.integer("budget"), 7);
  EXPECT_FALSE(v.boolean("occlusion"));
  EXPECT_EQ(v.text("mode"), "poly");
  EXPECT_EQ(v.numbers("levels"), std::vector<double>{0.3});
  // null means "not given".
  EXPECT_FALSE(parse(s, R"({"budget": null})").given("budget"));
}

TEST(Options, RefusalsNameTheOptionAsEachFaceSpellsIt) {
  const OptionSchema s = example();
  EXPECT_EQ(message([&] { parse(s, R"({"woodError": 2})"); }), "woodError must be in [0, 1], got 2");
  EXPECT_EQ(message([&] { parse(s, R"({"woodError": 2})", OptionFace::cli); }), "--wood-error must be in [0, 1], got 2");
  EXPECT_EQ(message([&] { parse(s, R"({"woodError": "NaN"})"); }), "woodError must be a finite number, got NaN");
  EXPECT_EQ(message([&] { parse(s, R"({"woodError": "-Infinity"})"); }), "woodError must be a finite number, got -Infinity");
  EXPECT_EQ(message([&] { parse(s, R"({"woodError": "big"})"); }), "woodError must be a number, got 'big'");
  EXPECT_EQ(message([&] { parse(s, R"({"budget": -5})"); }), "budget must be a whole number in [0, 100] triangles, got -5");
  EXPECT_EQ(message([&] { parse(s, R"({"budget": 2.5})"); }), "budget must be a whole number in [0, 100] triangles, got 2.5");
  EXPECT_EQ(message([&] { parse(s, R"({"occlusion": 1})", OptionFace::cli); }), "--no-occlusion must be true or false, got 1");
  EXPECT_EQ(message([&] { parse(s, R"({"mode": "x"})"); }), "mode must be one of alpha, poly, got 'x'");
  EXPECT_EQ(message([&] { parse(s, R"({"levels": [0.1, 5]})", OptionFace::cli); }),
            "--levels must be 1 to 3 numbers in (0, 1], got 0.1,5 (5 is out of range)");
  EXPECT_EQ(message([&] { parse(s, R"({"levels": []})"); }), "levels must be 1 to 3 numbers in (0, 1], got 0");
  EXPECT_EQ(message([&] { parse(s, R"({"wood": 1})"); }), "unknown example option 'wood' (woodError, budget, occlusion, mode, levels)");
  EXPECT_EQ(message([&] { parse(s, "[1]"); }), "example options must be an object");
  EXPECT_EQ(message([&] { parse(s, "{"); }), "example options are not valid JSON");
  EXPECT_EQ(message([&] { s.check("woodError", std::nan("")); }), "woodError must be a finite number, got nan");
}

TEST(Options, SchemaJsonAndHelpCarryTheDeclaration) {
  const OptionSchema s = example();
  const nlohmann::json j = nlohmann::json::parse(s.json());
  EXPECT_EQ(j["name"], "example");
  ASSERT_EQ(j["options"].size(), 5u);
  EXPECT_EQ(j["options"][0]["key"], "woodError");
  EXPECT_EQ(j["options"][0]["flag"], "--wood-error");
  EXPECT_EQ(j["options"][0]["default"], 0.5);
  EXPECT_EQ(j["options"][0]["max"], 1.0);
  EXPECT_EQ(j["options"][2]["flag"], "--no-occlusion");
  EXPECT_EQ(j["options"][4]["minOpen"], true);
  const std::string help = s.help();
  EXPECT_NE(help.find("--wood-error X"), std::string::npos);
  EXPECT_NE(help.find("(default 0.5; in [0, 1])"), std::string::npos);
  EXPECT_NE(help.find("--levels X,Y,... "), std::string::npos);
  EXPECT_NE(help.find("default 0.1,0.2"), std::string::npos);
  EXPECT_EQ(flag_from_key("influenceRadius"), "--influence-radius");
}

TEST(Options, CoreSchemasTakeTheirDefaultsFromTheStructs) {
  EXPECT_DOUBLE_EQ(tetrahedralize_schema().find("quality")->value, TetrahedralizeOptions{}.quality);
  EXPECT_EQ(read_schema().find("elements")->text, "node");
  const TreeOptions conifer = tree_sample_options(TreeSpecies::conifer);
  const TreeOptions o = tree_options(parse(tree_schema(), R"({"leaves": 10})"), conifer);
  EXPECT_EQ(o.leaf_count, 10);
  EXPECT_EQ(o.species, TreeSpecies::conifer);
  EXPECT_EQ(o.branching_depth, conifer.branching_depth);
}
