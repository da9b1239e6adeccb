// Terrain height, gap and normal for the flat ground and the step.
#include <gtest/gtest.h>

#include "multibody/terrain.h"

namespace {
using dircon::multibody::Terrain;

TEST(Terrain, FlatHeightAndGap) {
  const Terrain t = Terrain::flat(0.25);
  EXPECT_DOUBLE_EQ(t.height(3.0, -1.0), 0.25);
  EXPECT_DOUBLE_EQ(t.gap(Eigen::Vector3d(1.0, 2.0, 1.0)), 0.75);
  EXPECT_TRUE(t.normal(0.0, 0.0).isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(Terrain, StepRisesAtItsRiser) {
  const Terrain t = Terrain::step(/*step_x=*/0.5, /*step_height=*/0.2);
  EXPECT_DOUBLE_EQ(t.height(0.49, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(t.height(0.5, 0.0), 0.2);  // the riser counts as the top
  EXPECT_DOUBLE_EQ(t.height(2.0, 7.0), 0.2);
  EXPECT_DOUBLE_EQ(t.gap(Eigen::Vector3d(0.6, 0.0, 0.15)), -0.05);
  EXPECT_DOUBLE_EQ(t.gap(Eigen::Vector3d(0.4, 0.0, 0.15)), 0.15);
}
}  // namespace
