#include "cgrasp/grasp/c_shape.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace cgrasp::grasp {
namespace {

// Andrew's monotone chain, for checking that eq. 6 over all points equals eq. 6 over the hull.
std::vector<Eigen::Vector2f> convex_hull(std::vector<Eigen::Vector2f> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  const auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2f> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0.f) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0.f) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

CShape shape() {
  GripperDescription g;
  g.r1_m = 0.05;
  g.r2_m = 0.08;
  g.width_m = 0.04;
  g.body_length_m = 0.10;
  g.body_half_width_m = 0.03;
  return CShape::from(g);
}

TEST(CShape, Eq1MembershipHandComputed) {
  const CShape c = shape();
  EXPECT_TRUE(c.in_c_c(0.f, 0.f, -0.06f));     // palm: annulus on the -z side
  EXPECT_FALSE(c.in_c_c(0.f, 0.f, 0.06f));     // C_red: the opening toward +z
  EXPECT_TRUE(c.in_c_c(0.f, 0.06f, 0.01f));    // finger: |y| > r1, inside the annulus
  EXPECT_TRUE(c.in_c_c(0.f, -0.055f, 0.02f));  // other finger, near its tip
  EXPECT_FALSE(c.in_c_c(0.f, 0.03f, 0.f));     // inside C_in
  EXPECT_FALSE(c.in_c_c(0.03f, 0.f, -0.06f));  // outside the slab |x| <= w/2
  EXPECT_TRUE(c.in_c_c(0.02f, 0.f, -0.06f));   // on the slab's edge
  EXPECT_FALSE(c.in_c_c(0.f, 0.f, -0.09f));    // outside C_out
  EXPECT_FALSE(c.in_c_c(0.f, 0.07f, 0.05f));   // rho = 0.086 > r2
  EXPECT_FALSE(c.in_c_c(0.f, 0.f, -0.05f));    // on the inner surface: contact, not collision
}

TEST(CShape, PaperFrameIsHalfTurnAboutX) {
  // The paper's C_red is -r2 <= z_S <= 0 with |y_S| <= r1; with y_S = -y_G and z_S = -z_G a
  // point there must be free in G.
  const CShape c = shape();
  const float y_S = 0.02f, z_S = -0.07f;
  EXPECT_FALSE(c.in_c_c(0.f, -y_S, -z_S));
  EXPECT_TRUE(c.in_c_c(0.f, -y_S, z_S));  // its mirror is the palm
}

TEST(CShape, BodyBehindThePalm) {
  const CShape c = shape();
  EXPECT_TRUE(c.in_body(0.f, 0.f, -0.12f));
  EXPECT_TRUE(c.in_body(0.f, 0.f, -0.17f));
  EXPECT_FALSE(c.in_body(0.f, 0.f, -0.19f));    // past r2 + body length = 0.18
  EXPECT_FALSE(c.in_body(0.f, 0.04f, -0.12f));  // beside it
  EXPECT_FALSE(c.in_body(0.f, 0.f, -0.03f));    // inside C_in
  EXPECT_TRUE(c.collides(0.f, 0.f, -0.12f));
  EXPECT_TRUE(c.envelops(0.01f, 0.02f, 0.03f));
  EXPECT_FALSE(c.envelops(0.f, 0.04f, 0.04f));
}

TEST(CShape, ThickBodyAndWristHandComputed) {
  // The Robotiq-like hand of grasp/grippers/robotiq_2f85.yaml, rounded: body 0.04-0.14 m
  // behind the centre, |y| <= 0.065, |x| <= 0.035; wrist radius 0.045 from 0.11 to 0.295 m.
  GripperDescription g;
  g.r1_m = 0.0425;
  g.r2_m = 0.0625;
  g.width_m = 0.022;
  g.body_length_m = 0.0775;
  g.body_half_width_m = 0.065;
  g.body_half_depth_m = 0.035;
  g.body_front_m = 0.04;
  g.wrist_radius_m = 0.045;
  g.wrist_front_m = 0.11;
  g.wrist_back_m = 0.295;
  const CShape c = CShape::from(g);
  EXPECT_TRUE(c.in_body(0.03f, 0.06f, -0.10f));    // a body corner region, beside the finger slab
  EXPECT_FALSE(c.in_body(0.03f, 0.06f, -0.035f));  // in front of the body's face
  EXPECT_FALSE(c.in_body(0.04f, 0.f, -0.10f));     // beyond its half-depth
  EXPECT_FALSE(c.in_body(0.f, 0.07f, -0.10f));     // beyond its half-width
  EXPECT_FALSE(c.in_body(0.f, 0.f, -0.041f));      // the body never enters C_in (r1 = 0.0425)
  EXPECT_TRUE(c.in_body(0.03f, 0.03f, -0.25f));    // wrist: x^2 + y^2 = 0.0424^2
  EXPECT_FALSE(c.in_body(0.035f, 0.03f, -0.25f));  // 0.046 from the axis
  EXPECT_FALSE(c.in_body(0.f, 0.f, -0.30f));       // behind the wrist
  EXPECT_FALSE(c.in_c_c(0.03f, 0.06f, -0.10f));    // the C itself is unchanged
  // collides() is in_c_c() || in_body() on a grid over the hand's bounds.
  EXPECT_FLOAT_EQ(c.half_x_m(), 0.045f);
  EXPECT_FLOAT_EQ(c.half_y_m(), 0.065f);
  EXPECT_FLOAT_EQ(c.back_m(), 0.295f);
  int solid = 0;
  for (float x = -0.05f; x <= 0.05f; x += 0.005f) {
    for (float y = -0.07f; y <= 0.07f; y += 0.005f) {
      for (float z = -0.30f; z <= 0.07f; z += 0.005f) {
        const bool expected = c.in_c_c(x, y, z) || c.in_body(x, y, z);
        ASSERT_EQ(c.collides(x, y, z), expected) << x << " " << y << " " << z;
        solid += expected ? 1 : 0;
      }
    }
  }
  EXPECT_GT(solid, 1000);
}

TEST(CShape, Eq6CentreHandComputed) {
  // r1 = 0.05: (0, 0) -> 0.05; (0.03, 0.01) -> 0.01 + 0.04; (-0.05, 0.02) -> 0.02 + 0;
  // (0.06, -0.5) never meets the circle. First contact: 0.02.
  const std::vector<Eigen::Vector2f> hull = {{0.f, 0.f}, {0.03f, 0.01f}, {-0.05f, 0.02f}, {0.06f, -0.5f}};
  EXPECT_NEAR(centre_from_projected(hull, 0.05f), 0.02f, 1e-6f);
  const std::vector<Eigen::Vector2f> none = {{0.06f, 0.f}};
  EXPECT_TRUE(std::isinf(centre_from_projected(none, 0.05f)));
}

TEST(CShape, Eq6OverHullEqualsOverAllPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> y(-0.05f, 0.05f), z(-0.02f, 0.1f);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Eigen::Vector2f> pts(60);
    for (auto& p : pts) p = {y(rng), z(rng)};
    const std::vector<Eigen::Vector2f> hull = convex_hull(pts);
    ASSERT_LT(hull.size(), pts.size());
    EXPECT_NEAR(centre_from_projected(pts, 0.05f), centre_from_projected(hull, 0.05f), 1e-6f);
  }
}

TEST(CShape, CentredOnAFlatSurfaceTouchesIt) {
  // A flat face at z = 0 across the opening: the inner circle's top must touch it.
  std::vector<Eigen::Vector2f> pts;
  for (int i = -8; i <= 8; ++i) pts.emplace_back(0.005f * static_cast<float>(i), 0.f);
  const float zc = centre_from_projected(pts, 0.05f);
  EXPECT_NEAR(zc, std::sqrt(0.05f * 0.05f - 0.04f * 0.04f), 1e-6f);  // the outermost points touch first
  const CShape c = shape();
  for (const auto& p : pts) EXPECT_FALSE(c.in_c_c(0.f, p.x(), p.y() - zc)) << p.transpose();
}

}  // namespace
}  // namespace cgrasp::grasp
