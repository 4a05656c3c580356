// Surge front of synthetic particle sets whose front is known by construction.
#include <gtest/gtest.h>

#include "validation/surge_front.h"

namespace wcsph::validation {
namespace {

void add(sim::Snapshot& s, float x, float y, float z = 0.0f) {
  s.x.push_back(x);
  s.y.push_back(y);
  s.z.push_back(z);
}

TEST(SurgeFront, ALoneDropletIsNotTheFront) {
  sim::Snapshot s;
  for (int i = 0; i < 5; ++i) add(s, 0.1f * i, 0.0f);  // a row, spacing 0.1
  add(s, 2.0f, 0.0f);                                  // a droplet far ahead
  EXPECT_FLOAT_EQ(static_cast<float>(surge_front(s, 0.15)), 0.4f);
  add(s, 2.1f, 0.05f);  // a second droplet next to the first: now they are the front
  EXPECT_FLOAT_EQ(static_cast<float>(surge_front(s, 0.15)), 2.1f);
}

TEST(SurgeFront, DistanceCountsEveryAxis) {
  sim::Snapshot s;
  for (int i = 0; i < 3; ++i) add(s, 0.1f * i, 0.0f);
  add(s, 1.0f, 0.0f, 0.0f);
  add(s, 1.05f, 0.0f, 0.5f);  // near in x, far in z: two lone droplets
  EXPECT_FLOAT_EQ(static_cast<float>(surge_front(s, 0.15)), 0.2f);
}

TEST(SurgeFront, NoPairGivesTheLargestXAndNoParticleZero) {
  sim::Snapshot s;
  EXPECT_EQ(surge_front(s, 0.1), 0.0);
  add(s, 0.3f, 0.0f);
  add(s, 0.9f, 0.0f);
  EXPECT_FLOAT_EQ(static_cast<float>(surge_front(s, 0.1)), 0.9f);
}

}  // namespace
}  // namespace wcsph::validation
