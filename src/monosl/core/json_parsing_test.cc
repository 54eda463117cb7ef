#include "monosl/core/json_parsing.h"

#include <gtest/gtest.h>

#include "monosl/testing/error_message.h"

namespace monosl {
namespace {

TEST(JsonParsing, ARepeatedKeyIsRefusedAtAnyDepthWhileEqualKeysInSiblingObjectsAreFine) {
  EXPECT_EQ(ParseJsonText(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 3}, {"x": 4}]})", "ok.json")["c"][1]["x"], 4);
  EXPECT_EQ(testing::ErrorMessageOf([] { ParseJsonText(R"({"a": 1, "a": 2})", "top.json"); }),
            "top.json: the key a appears twice in one object; keep one");
  EXPECT_EQ(testing::ErrorMessageOf([] { ParseJsonText(R"({"p": [{"r": 1, "r": 1}]})", "deep.json"); }),
            "deep.json: the key r appears twice in one object; keep one");
  EXPECT_NE(testing::ErrorMessageOf([] { ParseJsonText(R"({"a": )", "cut.json"); }).find("cut.json: not valid JSON"), std::string::npos);
}

}  // namespace
}  // namespace monosl
