#include "server/http/static_files.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace corniche::http {
namespace {

namespace fs = std::filesystem;

class StaticFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ =
        fs::temp_directory_path() /
        ("corniche_static_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base_);
    fs::create_directories(base_ / "web" / "js");
    std::ofstream(base_ / "web" / "index.html") << "<html>index</html>";
    std::ofstream(base_ / "web" / "js" / "app.js") << "app";
    std::ofstream(base_ / "secret.txt") << "secret";
    fs::create_symlink(base_ / "secret.txt", base_ / "web" / "link.txt");
    root_ = fs::canonical(base_ / "web");
  }
  void TearDown() override { fs::remove_all(base_); }
  fs::path base_, root_;
};

TEST_F(StaticFilesTest, RootAndFilesResolveInsideTheWebRoot) {
  EXPECT_EQ(resolve_static(root_, "/").file, root_ / "index.html");
  EXPECT_EQ(resolve_static(root_, "/js/app.js").file, root_ / "js" / "app.js");
  EXPECT_EQ(resolve_static(root_, "/js/").status, StaticStatus::NotFound);  // no index there
}

TEST_F(StaticFilesTest, UnknownPathsAreNotFound) {
  EXPECT_EQ(resolve_static(root_, "/nope.html").status, StaticStatus::NotFound);
  EXPECT_EQ(resolve_static(root_, "/js").status, StaticStatus::NotFound);  // a folder
}

TEST_F(StaticFilesTest, EscapesAreRefused) {
  for (const char* p : {"/../secret.txt", "/js/../../secret.txt", "/..", "/js/..",
                        "/..\\secret.txt", "relative.txt", "/link.txt"})
    EXPECT_EQ(resolve_static(root_, p).status, StaticStatus::Refused) << p;
  EXPECT_EQ(resolve_static(root_, std::string_view("/a\0b", 4)).status, StaticStatus::Refused);
}

TEST(MimeType, CommonExtensions) {
  EXPECT_STREQ(mime_type("a.js"), "text/javascript; charset=utf-8");
  EXPECT_STREQ(mime_type("a.html"), "text/html; charset=utf-8");
  EXPECT_STREQ(mime_type("a.bin"), "application/octet-stream");
}

}  // namespace
}  // namespace corniche::http
