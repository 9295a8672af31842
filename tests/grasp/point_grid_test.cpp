#include "cgrasp/grasp/point_grid.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <set>
#include <span>
#include <vector>

namespace cgrasp::grasp {
namespace {

TEST(PointGrid, RadiusQueryMatchesBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f);
  std::vector<Eigen::Vector3f> pts(3000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng) + 1.f};
  PointGrid grid(pts.size());
  ASSERT_TRUE(grid.build(pts, 0.02f).ok());
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3f c(u(rng), u(rng), u(rng) + 1.f);
    const float r = 0.01f + 0.001f * static_cast<float>(q);
    std::set<std::uint32_t> expected, got;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if ((pts[i] - c).squaredNorm() <= r * r) expected.insert(static_cast<std::uint32_t>(i));
    }
    grid.for_each_within(c, r, [&](std::uint32_t i, float) { got.insert(i); });
    EXPECT_EQ(got, expected);
  }
}

TEST(PointGrid, DenseTableVisitsWhatTheHashVisitsInTheSameOrder) {
  // The same cluster twice: alone (its cells fit the dense table) and with one point 50 m away
  // (the box of cells is then far too large: hash probes). Every query must meet the same
  // points in the same order, the order the grasp search's sums depend on.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  std::vector<Eigen::Vector3f> cluster(2000);
  for (auto& p : cluster) p = {u(rng), u(rng), 0.5f * u(rng) + 1.f};
  std::vector<Eigen::Vector3f> spread = cluster;
  spread.emplace_back(50.f, -50.f, 1.f);
  PointGrid dense(spread.size()), hashed(spread.size());
  ASSERT_TRUE(dense.build(cluster, 0.015f).ok());
  ASSERT_TRUE(hashed.build(spread, 0.015f).ok());
  EXPECT_TRUE(dense.dense_cells());
  EXPECT_FALSE(hashed.dense_cells());
  for (int q = 0; q < 40; ++q) {
    // Queries inside, across the edge of and outside the cluster's box.
    const Eigen::Vector3f c(2.f * u(rng), 2.f * u(rng), u(rng) + 1.f);
    const float r = 0.005f + 0.002f * static_cast<float>(q);
    std::vector<std::uint32_t> a, b;
    dense.for_each_within(c, r, [&](std::uint32_t i, float) { a.push_back(i); });
    hashed.for_each_within(c, r, [&](std::uint32_t i, float) { b.push_back(i); });
    EXPECT_EQ(a, b) << "query " << q;
    std::vector<std::uint32_t> cells_a, cells_b;
    dense.for_each_cell_near(c, r, [&](std::uint32_t cell) { cells_a.push_back(cell); });
    hashed.for_each_cell_near(c, r, [&](std::uint32_t cell) { cells_b.push_back(cell); });
    EXPECT_EQ(cells_a, cells_b) << "query " << q;
  }
}

TEST(PointGrid, RebuildsOnFewerPointsAfterMany) {
  // The hash table's active size follows each build's point count: a large build, a small one
  // and a large one again must all answer exactly (no cell of an earlier build left over).
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f);
  std::vector<Eigen::Vector3f> many(5000), few(40);
  for (auto& p : many) p = {u(rng), u(rng), u(rng)};
  for (auto& p : few) p = {0.1f * u(rng), 0.1f * u(rng), 0.1f * u(rng)};
  PointGrid grid(many.size());
  for (const auto* pts : {&many, &few, &many, &few}) {
    ASSERT_TRUE(grid.build(*pts, 0.01f).ok());
    for (int q = 0; q < 20; ++q) {
      const Eigen::Vector3f c(0.1f * u(rng), 0.1f * u(rng), 0.1f * u(rng));
      std::set<std::uint32_t> expected, got;
      for (std::size_t i = 0; i < pts->size(); ++i) {
        if (((*pts)[i] - c).squaredNorm() <= 0.02f * 0.02f) expected.insert(static_cast<std::uint32_t>(i));
      }
      grid.for_each_within(c, 0.02f, [&](std::uint32_t i, float) { got.insert(i); });
      EXPECT_EQ(got, expected) << pts->size() << " points";
    }
  }
}

TEST(PointGrid, CapacityAndBadPoints) {
  std::vector<Eigen::Vector3f> pts(11, Eigen::Vector3f::Zero());
  PointGrid grid(10);
  EXPECT_EQ(grid.build(pts, 0.01f).code(), lib::ErrorCode::kCapacityExceeded);
  pts.resize(2);
  pts[1] = Eigen::Vector3f(std::nanf(""), 0, 0);
  EXPECT_EQ(grid.build(pts, 0.01f).code(), lib::ErrorCode::kInvalidArgument);
}

TEST(VoxelFilter, CentroidPerVoxel) {
  const std::vector<Eigen::Vector3f> pts = {{0.001f, 0.001f, 0.001f}, {0.003f, 0.003f, 0.003f}, {0.011f, 0.f, 0.f}};
  VoxelFilter filter(8);
  std::vector<Eigen::Vector3f> out(8);
  auto n = filter.filter(pts, 0.01f, out);
  ASSERT_TRUE(n.ok());
  ASSERT_EQ(*n, 2u);
  EXPECT_TRUE(out[0].isApprox(Eigen::Vector3f(0.002f, 0.002f, 0.002f)));
  EXPECT_TRUE(out[1].isApprox(Eigen::Vector3f(0.011f, 0.f, 0.f)));
  VoxelFilter small(1);
  EXPECT_EQ(small.filter(pts, 0.01f, out).status().code(), lib::ErrorCode::kCapacityExceeded);
}

TEST(VoxelFilter, SameCentroidsInInputOrderAcrossCalls) {
  // More points than one prefetch block (1024), voxels visited out of order, a second call on a
  // subset: every centroid is the mean of its voxel, numbered in order of first occurrence.
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.f, 0.1f);
  std::vector<Eigen::Vector3f> pts(5000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  VoxelFilter filter(pts.size());
  std::vector<Eigen::Vector3f> out(pts.size());
  for (std::size_t count : {pts.size(), std::size_t{700}, pts.size()}) {
    const std::span<const Eigen::Vector3f> in(pts.data(), count);
    auto n = filter.filter(in, 0.01f, out);
    ASSERT_TRUE(n.ok()) << n.status().to_string();
    std::vector<Eigen::Vector3i> order;
    std::vector<Eigen::Vector3d> sum;
    std::vector<int> hits;
    for (const auto& p : in) {
      const Eigen::Vector3i v((p * (1.f / 0.01f)).array().floor().cast<int>());  // as voxel_of() rounds
      std::size_t k = 0;
      while (k < order.size() && order[k] != v) ++k;
      if (k == order.size()) order.push_back(v), sum.emplace_back(Eigen::Vector3d::Zero()), hits.push_back(0);
      sum[k] += p.cast<double>();
      ++hits[k];
    }
    ASSERT_EQ(*n, order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      EXPECT_LT((out[k].cast<double>() - sum[k] / hits[k]).norm(), 1e-6) << k;
    }
  }
}

TEST(VoxelFilter, CropInTheWalkKeepsWhatACropFirstKeeps) {
  // NaN and infinite points, points outside the box and outside the range ring, and points
  // far beyond voxel range that the box drops: sum() with the crop gives the centroids of
  // filtering the points kept by the crop's own test, bit for bit, and counts the finite ones.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  std::uniform_int_distribution<int> kind(0, 9);
  VoxelCrop crop;
  crop.lo_F = Eigen::Vector3f(-0.2f, -0.25f, -0.1f);
  crop.hi_F = Eigen::Vector3f(0.2f, 0.15f, 0.25f);
  crop.p_F = Eigen::Vector3f(0.f, 0.f, -0.5f);
  crop.r_min2 = 0.45f * 0.45f;
  crop.r_max2 = 0.7f * 0.7f;
  std::vector<Eigen::Vector3f> pts(5000);
  std::size_t finite = 0;
  for (auto& p : pts) {
    p = {u(rng), u(rng), u(rng)};
    const int k = kind(rng);
    if (k == 0) p.y() = std::numeric_limits<float>::quiet_NaN();
    if (k == 1) p.x() = std::numeric_limits<float>::infinity();
    if (k == 2) p.z() = 1e9f;  // beyond voxel range, outside the box
    finite += p.allFinite() ? 1 : 0;
  }
  std::vector<Eigen::Vector3f> kept;
  for (const auto& p : pts) {
    const bool in_box = !((p.array() < crop.lo_F.array()).any() || (p.array() > crop.hi_F.array()).any());
    const float r2 = (p - crop.p_F).squaredNorm();
    if (p.allFinite() && in_box && !(r2 < crop.r_min2 || r2 > crop.r_max2)) kept.push_back(p);
  }
  ASSERT_GT(kept.size(), 500u);
  ASSERT_LT(kept.size(), 3000u);
  VoxelFilter filter(pts.size());
  std::vector<Eigen::Vector3f> expected(pts.size()), out(pts.size());
  auto n_expected = filter.filter(kept, 0.01f, expected);
  ASSERT_TRUE(n_expected.ok());
  auto sums = filter.sum(pts, 0.01f, &crop);
  ASSERT_TRUE(sums.ok()) << sums.status().to_string();
  EXPECT_EQ(sums->kept, kept.size());
  EXPECT_EQ(sums->finite, finite);
  auto n = filter.centroids(out);
  ASSERT_TRUE(n.ok());
  ASSERT_EQ(*n, *n_expected);
  for (std::size_t k = 0; k < *n; ++k) EXPECT_EQ(out[k], expected[k]) << k;
  // Without a crop the non-finite points are an error, and no voxel is left after it.
  EXPECT_EQ(filter.sum(pts, 0.01f, nullptr).status().code(), lib::ErrorCode::kInvalidArgument);
  auto none = filter.centroids(out);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(*none, 0u);
  // A kept point beyond voxel range is an error, not dropped.
  VoxelCrop wide = crop;
  wide.lo_F = Eigen::Vector3f::Constant(-1e10f);
  wide.hi_F = Eigen::Vector3f::Constant(1e10f);
  wide.r_min2 = 0.f;
  wide.r_max2 = std::numeric_limits<float>::max();
  EXPECT_EQ(filter.sum(pts, 0.01f, &wide).status().code(), lib::ErrorCode::kInvalidArgument);
  // centroids() into too small an output.
  ASSERT_TRUE(filter.sum(pts, 0.01f, &crop).ok());
  std::vector<Eigen::Vector3f> small(*n - 1);
  EXPECT_EQ(filter.centroids(small).status().code(), lib::ErrorCode::kCapacityExceeded);
}

}  // namespace
}  // namespace cgrasp::grasp
