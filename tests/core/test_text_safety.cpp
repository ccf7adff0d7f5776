// Text that reaches a message or a JSON file from a file mock3d did not write (found by the
// fuzz harnesses, docs/reliability.md): refusals stay one line whatever they quote, numbers past a
// double's range are refused as numbers, text that is not UTF-8 becomes UTF-8, and a scene saved
// and read again is the same scene.
#include <gtest/gtest.h>

#include "core_test_util.h"
#include "mock3d/core/error.h"
#include "mock3d/core/light_path.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/core/utf8.h"

namespace mock3d {
namespace {

using test::expect_error;

TEST(TextSafety, ErrorsEscapeTheControlCharactersTheyQuote) {
  const Error e("layer.ora: stack.xml: <layer name=\"a\nb\tc\x01\">: no src");
  EXPECT_STREQ(e.what(), "layer.ora: stack.xml: <layer name=\"a\\nb\\tc\\x01\">: no src");
  const std::string m = expect_error([] { fail("x.json", std::string("key \"\r\x7f\"")); }, {});
  EXPECT_EQ(m, "x.json: key \"\\r\\x7f\"");
  EXPECT_EQ(Error("caf\xc3\xa9 is fine").what(), std::string("caf\xc3\xa9 is fine"));  // UTF-8 passes as it is
}

TEST(TextSafety, NumbersBeyondADoubleAreRefusedAsInvalidJson) {
  const std::string scene = R"({"format": "mock3d-scene/1", "lights": [{"position": [1e999, 0, 1]}], "layers": [{"shape": "s.png"}]})";
  expect_error([&] { parse_scene(scene, "big.json", "."); },
               {"big.json: not valid JSON: number overflow parsing '1e999' (numbers must be finite)"});
  const std::string path = R"({"format": "mock3d-light-path/1", "keys": [{"frame": 1, "light": {"position": [0, -1e400, 1]}}]})";
  expect_error([&] { parse_light_path(path, "path.json"); }, {"path.json: not valid JSON: number overflow parsing '-1e400'"});
}

TEST(TextSafety, TextThatIsNotUtf8IsReadAsWindows1252) {
  EXPECT_TRUE(is_utf8("plain"));
  EXPECT_TRUE(is_utf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8e\xa8"));  // 2-, 3- and 4-byte forms
  EXPECT_FALSE(is_utf8("caf\xe9"));           // Latin-1
  EXPECT_FALSE(is_utf8("\xc0\xaf"));          // an overlong '/'
  EXPECT_FALSE(is_utf8("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(is_utf8("\xf4\x90\x80\x80"));  // past U+10FFFF
  EXPECT_FALSE(is_utf8("ab\xe2\x82"));        // cut short
  EXPECT_EQ(as_utf8("caf\xe9"), "caf\xc3\xa9");
  EXPECT_EQ(as_utf8("\x80 5"), "\xe2\x82\xac 5");  // Windows-1252's euro sign
  EXPECT_EQ(as_utf8("\x81"), "\xef\xbf\xbd");      // unassigned: U+FFFD
  EXPECT_EQ(as_utf8("caf\xc3\xa9"), "caf\xc3\xa9");
}

TEST(TextSafety, ASceneSavedAndReadAgainIsTheSameScene) {
  // The fuzzer's input: a card normal read from the file is normalised; written and read again,
  // it used to move in its last digits every time.
  const std::string dir = std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/assets";
  const std::string found = read_text_file(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/scene/billboard_normal_round_trip.json");
  const std::string once = scene_to_json(parse_scene(found, "found.json", dir));
  const std::string twice = scene_to_json(parse_scene(once, "once.json", dir));
  EXPECT_EQ(once, twice);
  Scene s = parse_scene(once, "once.json", dir);
  s.layers[0].name = "ba\xef" "d";  // a name from a file that is not UTF-8 is still written
  EXPECT_NO_THROW(scene_to_json(s));
}

}  // namespace
}  // namespace mock3d
