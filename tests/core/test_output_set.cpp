// Several outputs written all or nothing (output_set.h): nothing is replaced until commit, an
// abandoned set leaves every existing file as it was and no temporary behind.
#include <gtest/gtest.h>

#include <filesystem>

#include "mock3d/core/error.h"
#include "mock3d/core/output_set.h"
#include "mock3d/core/text_file.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {

std::vector<std::string> names(const std::string& dir) {
  std::vector<std::string> n;
  for (const auto& e : fs::directory_iterator(dir)) n.push_back(e.path().filename().string());
  std::sort(n.begin(), n.end());
  return n;
}

TEST(OutputSet, CommitReplacesEveryTargetAtOnce) {
  const std::string dir = test::temp_dir();
  write_text_file(dir + "/a.png", "old a");
  OutputSet set;
  const std::string ta = set.stage(dir + "/a.png"), tb = set.stage(dir + "/b.json");
  EXPECT_EQ(fs::path(ta).extension(), ".png") << "the writers pick the format from the extension";
  write_text_file(ta, "new a");
  write_text_file(tb, "new b");
  EXPECT_EQ(read_text_file(dir + "/a.png"), "old a") << "nothing replaced before commit";
  set.commit();
  EXPECT_EQ(read_text_file(dir + "/a.png"), "new a");
  EXPECT_EQ(read_text_file(dir + "/b.json"), "new b");
  EXPECT_EQ(names(dir), (std::vector<std::string>{"a.png", "b.json"}));
}

TEST(OutputSet, AnAbandonedSetLeavesEverythingAsItWas) {
  const std::string dir = test::temp_dir();
  write_text_file(dir + "/a.png", "old a");
  try {
    OutputSet set;
    write_text_file(set.stage(dir + "/a.png"), "new a");
    write_text_file(set.stage(dir + "/b.json"), "new b");
    throw Error("the render failed");
  } catch (const Error&) {
  }
  EXPECT_EQ(read_text_file(dir + "/a.png"), "old a");
  EXPECT_EQ(names(dir), std::vector<std::string>{"a.png"}) << "no temporary left behind";
}

TEST(OutputSet, RefusesAMissingFolderAndATargetStagedTwice) {
  const std::string dir = test::temp_dir();
  OutputSet set;
  EXPECT_THROW(set.stage(dir + "/no/such/a.png"), Error);
  set.stage(dir + "/a.png");
  EXPECT_THROW(set.stage(dir + "/./a.png"), Error);
}

}  // namespace
}  // namespace mock3d
