// FlatNearestNeighbors against OMPL's exact linear structure on random joint states: the same
// nearest, k nearest and neighbours within a radius, after adds and removes; an empty set throws.
#include "cgrasp/motion/flat_nearest_neighbors.hpp"

#include <gtest/gtest.h>

#include <ompl/datastructures/NearestNeighborsLinear.h>

#include <memory>
#include <random>
#include <vector>

namespace cgrasp::motion {
namespace {

namespace ob = ompl::base;

struct Motion {
  ob::State* state = nullptr;
};

class FlatNearestNeighborsTest : public ::testing::Test {
 protected:
  FlatNearestNeighborsTest() : space_(std::make_shared<ob::RealVectorStateSpace>(kNumJoints)) {
    space_->setBounds(-3.0, 3.0);
    const auto distance = [this](const Motion* a, const Motion* b) { return space_->distance(a->state, b->state); };
    flat_.setDistanceFunction(distance);
    linear_.setDistanceFunction(distance);
  }
  ~FlatNearestNeighborsTest() override {
    for (Motion& m : motions_) space_->freeState(m.state);
  }
  // n random motions (their storage fixed before any pointer is taken).
  void make_motions(std::size_t n) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    motions_.resize(n);
    for (Motion& m : motions_) {
      m.state = space_->allocState();
      double* v = m.state->as<ob::RealVectorStateSpace::StateType>()->values;
      for (int j = 0; j < kNumJoints; ++j) v[j] = u(rng);
    }
  }

  std::shared_ptr<ob::RealVectorStateSpace> space_;
  std::vector<Motion> motions_;
  FlatNearestNeighbors<Motion*> flat_;
  ompl::NearestNeighborsLinear<Motion*> linear_;
};

TEST_F(FlatNearestNeighborsTest, AnswersAsTheLinearScan) {
  make_motions(600);
  for (std::size_t i = 0; i < 500; ++i) {
    flat_.add(&motions_[i]);
    linear_.add(&motions_[i]);
  }
  for (std::size_t i = 0; i < 500; i += 3) {
    ASSERT_TRUE(flat_.remove(&motions_[i]));
    ASSERT_TRUE(linear_.remove(&motions_[i]));
  }
  EXPECT_FALSE(flat_.remove(&motions_[550]));  // never added
  ASSERT_EQ(flat_.size(), linear_.size());
  std::vector<Motion*> flat_k;
  std::vector<Motion*> linear_k;
  for (std::size_t q = 500; q < 600; ++q) {
    Motion* query = &motions_[q];
    EXPECT_EQ(flat_.nearest(query), linear_.nearest(query)) << "query " << q;
    flat_.nearestK(query, 7, flat_k);
    linear_.nearestK(query, 7, linear_k);
    EXPECT_EQ(flat_k, linear_k) << "query " << q;
    flat_.nearestR(query, 4.0, flat_k);
    linear_.nearestR(query, 4.0, linear_k);
    EXPECT_EQ(flat_k, linear_k) << "query " << q;
  }
  std::vector<Motion*> listed;
  flat_.list(listed);
  EXPECT_EQ(listed.size(), flat_.size());
  flat_.clear();
  EXPECT_EQ(flat_.size(), 0U);
  EXPECT_THROW((void)flat_.nearest(&motions_[0]), ompl::Exception);
}

}  // namespace
}  // namespace cgrasp::motion
