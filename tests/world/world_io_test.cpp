#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "cgrasp/world/world_model.hpp"
#include "synthetic_scene.hpp"

namespace cgrasp::world {
namespace {

class WorldIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("cgrasp_world_io_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    WorldConfig c;
    auto m = WorldModel::create(c);
    ASSERT_TRUE(m.ok());
    model_ = std::move(m).value();
    const test::SyntheticScene scene = test::SyntheticScene::render(320, 240);
    ASSERT_TRUE(model_->integrate(scene.points_C, scene.X_WC).ok());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<WorldModel> fresh(double resolution_m = 0.02) {
    WorldConfig c;
    c.resolution_m = resolution_m;
    return std::move(WorldModel::create(c)).value();
  }
  void write(const std::filesystem::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }
  std::string read(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  std::filesystem::path dir_;
  std::unique_ptr<WorldModel> model_;
};

TEST_F(WorldIo, SaveLoadRoundTrip) {
  const auto file = dir_ / "map.bt";
  ASSERT_TRUE(model_->save_bt(file).ok());
  auto loaded = fresh();
  ASSERT_TRUE(loaded->load_bt(file).ok());
  EXPECT_EQ(loaded->tree_bytes(), loaded->octree().memoryUsage());
  std::size_t compared = 0;
  for (auto it = model_->octree().begin_leafs(); it != model_->octree().end_leafs(); ++it) {
    const lib::Vector3 p(it.getX(), it.getY(), it.getZ());
    // .bt stores maximum-likelihood states: occupied / free survive, exact log-odds do not.
    ASSERT_EQ(loaded->occupancy(p), model_->occupancy(p));
    ++compared;
  }
  EXPECT_GT(compared, 1000u);
  // A loaded map keeps integrating.
  const test::SyntheticScene scene = test::SyntheticScene::render(160, 120);
  EXPECT_TRUE(loaded->integrate(scene.points_C, scene.X_WC).ok());
  EXPECT_EQ(loaded->tree_bytes(), loaded->octree().memoryUsage());
}

TEST_F(WorldIo, MissingFileIsNotFound) {
  auto m = fresh();
  EXPECT_EQ(m->load_bt(dir_ / "nope.bt").code(), lib::ErrorCode::kNotFound);
}

TEST_F(WorldIo, AFolderOrDeviceIsNotARegularBtFile) {
  auto m = fresh();
  const lib::Status folder = m->load_bt(dir_);
  EXPECT_EQ(folder.code(), lib::ErrorCode::kIoError) << folder.to_string();
  EXPECT_NE(folder.message().find("regular"), std::string_view::npos) << folder.to_string();
  EXPECT_EQ(m->load_bt("/dev/zero").code(), lib::ErrorCode::kIoError);
}

TEST_F(WorldIo, GarbageIsAParseErrorAndKeepsTheMap) {
  const auto file = dir_ / "garbage.bt";
  write(file, "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n");
  const std::size_t before = model_->octree().size();
  EXPECT_EQ(model_->load_bt(file).code(), lib::ErrorCode::kParseError);
  EXPECT_EQ(model_->octree().size(), before);
  write(file, "");
  EXPECT_EQ(model_->load_bt(file).code(), lib::ErrorCode::kParseError);
  write(file, "# Octomap OcTree binary file\nid ColorOcTree\nsize 1\nres 0.02\ndata\n\0\0");
  EXPECT_EQ(model_->load_bt(file).code(), lib::ErrorCode::kParseError);
  write(file, "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.02\n");
  EXPECT_EQ(model_->load_bt(file).code(), lib::ErrorCode::kParseError);
}

TEST_F(WorldIo, TruncatedFilesAreParseErrorsAtEveryLength) {
  const auto good = dir_ / "good.bt";
  ASSERT_TRUE(model_->save_bt(good).ok());
  const std::string bytes = read(good);
  ASSERT_GT(bytes.size(), 200u);
  const auto cut = dir_ / "cut.bt";
  const std::size_t before = model_->octree().size();
  for (std::size_t length : {std::size_t{10}, std::size_t{40}, bytes.size() / 3, bytes.size() / 2, bytes.size() - 1}) {
    write(cut, bytes.substr(0, length));
    const lib::Status st = model_->load_bt(cut);
    EXPECT_EQ(st.code(), lib::ErrorCode::kParseError) << "length " << length << ": " << st.to_string();
    EXPECT_EQ(model_->octree().size(), before);
  }
  // A flipped bit that claims children where there are none: caught by the node count.
  std::string corrupt = bytes;
  corrupt[bytes.size() - 1] = static_cast<char>(0xFF);
  write(cut, corrupt);
  EXPECT_EQ(model_->load_bt(cut).code(), lib::ErrorCode::kParseError);
}

TEST_F(WorldIo, RandomBodiesAndFlippedBytesNeverCrash) {
  const auto good = dir_ / "good.bt";
  ASSERT_TRUE(model_->save_bt(good).ok());
  const std::string bytes = read(good);
  const std::size_t body = bytes.find("data\n") + 5;
  ASSERT_LT(body, bytes.size());
  const auto file = dir_ / "fuzz.bt";
  unsigned state = 12345;
  const auto next = [&state] {
    state = state * 1103515245u + 12345u;
    return state >> 16;
  };
  auto m = fresh();
  for (int trial = 0; trial < 40; ++trial) {
    std::string mutated = bytes;
    if (trial % 2 == 0) {
      mutated.resize(body + next() % 4000);
      for (std::size_t i = body; i < mutated.size(); ++i) mutated[i] = static_cast<char>(next());
    } else {
      for (int flips = 0; flips < 4; ++flips) mutated[body + next() % (bytes.size() - body)] ^= char(1 << (next() % 8));
    }
    write(file, mutated);
    const lib::Status st = m->load_bt(file);
    // Either a well-formed tree (then its bookkeeping is right) or a parse error.
    if (st.ok()) {
      EXPECT_EQ(m->tree_bytes(), m->octree().memoryUsage());
      m->clear();
    } else {
      EXPECT_EQ(st.code(), lib::ErrorCode::kParseError) << st.to_string();
      EXPECT_EQ(m->octree().size(), 0u);
    }
  }
}

TEST_F(WorldIo, OtherResolutionIsInvalidArgument) {
  const auto file = dir_ / "map.bt";
  ASSERT_TRUE(model_->save_bt(file).ok());
  auto other = fresh(0.05);
  EXPECT_EQ(other->load_bt(file).code(), lib::ErrorCode::kInvalidArgument);
}

TEST_F(WorldIo, LoadRespectsTheMemoryCap) {
  const auto file = dir_ / "map.bt";
  ASSERT_TRUE(model_->save_bt(file).ok());
  WorldConfig c;
  auto probe = std::move(WorldModel::create(c)).value();
  c.memory_cap_bytes = probe->buffer_bytes() + 1000;
  auto small = std::move(WorldModel::create(c)).value();
  EXPECT_EQ(small->load_bt(file).code(), lib::ErrorCode::kCapacityExceeded);
  EXPECT_EQ(small->octree().size(), 0u);
}

}  // namespace
}  // namespace cgrasp::world
