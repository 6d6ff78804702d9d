// Scene names on the command line: a bare name is a scene of the assets folder even when a file
// of that name sits in the working directory (build/bin holds a `corniche` executable).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "server/core/world_factory.hpp"

namespace fs = std::filesystem;

namespace {

// Runs the test body from a fresh temporary directory and restores the working directory.
class ResolveScene : public ::testing::Test {
 protected:
  void SetUp() override {
    old_ = fs::current_path();
    dir_ =
        fs::temp_directory_path() /
        ("corniche_resolve_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    fs::current_path(dir_);
  }
  void TearDown() override {
    fs::current_path(old_);
    fs::remove_all(dir_);
  }
  fs::path old_, dir_;
};

const fs::path kAssets = CORNICHE_SOURCE_DIR "/assets";

TEST_F(ResolveScene, BareNameIsTheAssetsSceneEvenWhenAFileOfThatNameIsHere) {
  std::ofstream("corniche") << "\x7f"
                               "ELF not a scene";
  EXPECT_EQ(corniche::core::resolve_scene("corniche", kAssets), kAssets / "scenes/corniche.yaml");
}

TEST_F(ResolveScene, PathsAndFilesWithExtensionAreTakenAsGiven) {
  std::ofstream("flat.yaml") << "terrain: []\n";
  EXPECT_EQ(corniche::core::resolve_scene("flat.yaml", kAssets), fs::absolute("flat.yaml"));
  fs::create_directories("sub");
  std::ofstream("sub/flat") << "terrain: []\n";
  EXPECT_EQ(corniche::core::resolve_scene("sub/flat", kAssets), fs::absolute("sub/flat"));
}

TEST_F(ResolveScene, BareNameWithoutAnAssetsSceneFallsBackToTheFileHere) {
  std::ofstream("my_scene") << "terrain: []\n";
  EXPECT_EQ(corniche::core::resolve_scene("my_scene", kAssets), fs::absolute("my_scene"));
}

TEST_F(ResolveScene, UnknownNameNamesBothPlaces) {
  try {
    corniche::core::resolve_scene("nowhere", kAssets);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'nowhere'"), std::string::npos) << m;
    EXPECT_NE(m.find("scenes/nowhere.yaml"), std::string::npos) << m;
  }
}

}  // namespace
