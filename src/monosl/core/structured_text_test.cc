#include "monosl/core/structured_text.h"

#include <gtest/gtest.h>

#include "monosl/core/error.h"

namespace monosl {
namespace {

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(StructuredText, JsonOrYamlIsToldByTheFirstCharacter) {
  EXPECT_TRUE(IsJsonText("  \n{\"a\": 1}"));
  EXPECT_TRUE(IsJsonText("[1, 2]"));
  EXPECT_FALSE(IsJsonText("a: 1\n"));
  EXPECT_FALSE(IsJsonText("%YAML:1.0\na: 1\n"));
  EXPECT_FALSE(IsJsonText(""));
  // The same tree either way; YAML's "yes" is a boolean, JSON's "yes" text.
  EXPECT_EQ(ParseStructuredText(R"({"a": [1, 2.5], "b": {"c": "yes"}})", "x"), ParseStructuredText("a: [1, 2.5]\nb: {c: 'yes'}\n", "x"));
  EXPECT_EQ(ParseStructuredText("b: yes\n", "x")["b"], true);
  EXPECT_NE(MessageOf([] { ParseStructuredText("{a: 1}", "x.yaml"); }).find("x.yaml: not valid JSON"), std::string::npos)
      << "text that opens like JSON is read as JSON";
}

TEST(StructuredText, AnUnknownKeyNamesTheFileThePathAndTheKey) {
  const nlohmann::json value = {{"albedo", 0.5}, {"colr", 1}};
  EXPECT_EQ(MessageOf([&] { RequireKnownKeys(value, "s.yaml: primitives[2]", {"albedo"}, "see docs/formats.md"); }),
            "s.yaml: primitives[2]: unknown key 'colr' (see docs/formats.md)");
  EXPECT_EQ(MessageOf([&] { RequireKnownKeys(value, "s.yaml", {"albedo"}); }), "s.yaml: unknown key 'colr'");
  EXPECT_EQ(MessageOf([&] { RequireKnownKeys(value, "s.yaml", {"albedo", "colr"}); }), "");
  EXPECT_EQ(MessageOf([&] { RequireKnownKeys(nlohmann::json::array({1}), "s.yaml", {}); }), "") << "only a map has keys";
}

}  // namespace
}  // namespace monosl
