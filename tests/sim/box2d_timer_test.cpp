// Box2D's profiling timers are turned off (sim/box2d_timer.cpp): the definitions in force are
// ours, both for a b2Timer made here and for the ones b2World::Step makes inside libbox2d.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace mmrl::sim {
namespace {

TEST(Box2dTimers, AreOffInsideBox2dToo) {
  const b2Timer timer;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(timer.GetMilliseconds(), 0.0f);  // Box2D's own reads about 20

  b2World world(b2Vec2(0.0f, 0.0f));
  b2BodyDef def;
  def.type = b2_dynamicBody;
  b2Body* body = world.CreateBody(&def);
  b2CircleShape circle;
  circle.m_radius = 0.1f;
  body->CreateFixture(&circle, 1.0f);
  body->SetLinearVelocity(b2Vec2(1.0f, 0.0f));
  for (int i = 0; i < 200; ++i) world.Step(0.01f, 8, 3);
  EXPECT_EQ(world.GetProfile().step, 0.0f);
  EXPECT_EQ(world.GetProfile().solve, 0.0f);
  EXPECT_GT(body->GetPosition().x, 1.9f);  // the physics itself ran
}

}  // namespace
}  // namespace mmrl::sim
