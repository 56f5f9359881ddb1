#include "sim/soccer_world.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>

namespace mmrl::sim {
namespace {

enum Tag : std::uintptr_t { kWall = 1, kRobot = 2, kBall = 3, kOpponent = 4 };

b2Vec2 V(Vec2 v) { return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y)); }
float F(double v) { return static_cast<float>(v); }

b2Body* MakeBody(b2World& world, b2BodyType type, b2Vec2 at, float angle) {
  b2BodyDef def;
  def.type = type;
  def.position = at;
  def.angle = angle;
  return world.CreateBody(&def);
}

void AddFixture(b2Body* body, const b2Shape& shape, double density, double restitution, Tag tag) {
  b2FixtureDef def;
  def.shape = &shape;
  def.density = F(density);
  def.friction = 0.3f;
  def.restitution = F(restitution);
  def.userData.pointer = tag;
  body->CreateFixture(&def);
}

// The first contact of the process, made once before any world is built (see the header).
void WarmUpContactTables() {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2BodyDef def;
  def.type = b2_dynamicBody;
  b2Body* a = world.CreateBody(&def);
  def.position.Set(0.05f, 0.0f);
  b2Body* b = world.CreateBody(&def);
  b2CircleShape circle;
  circle.m_radius = 0.1f;
  a->CreateFixture(&circle, 1.0f);
  b->CreateFixture(&circle, 1.0f);
  b2PolygonShape box;
  box.SetAsBox(0.1f, 0.1f);
  a->CreateFixture(&box, 1.0f);
  b->CreateFixture(&box, 1.0f);
  world.Step(0.01f, 1, 1);
}

std::once_flag warm_up_once;

}  // namespace

extern const bool kBox2dTimersOff;  // sim/box2d_timer.cpp: Box2D's profiling timers, turned off

struct SoccerWorld::Contacts : public b2ContactListener {
  bool robot_opponent = false;
  void BeginContact(b2Contact* contact) override {
    const auto a = contact->GetFixtureA()->GetUserData().pointer;
    const auto b = contact->GetFixtureB()->GetUserData().pointer;
    if ((a == kRobot && b == kOpponent) || (a == kOpponent && b == kRobot)) robot_opponent = true;
  }
};

SoccerWorld::SoccerWorld(const TrialSpec& spec, const Spawn& spawn)
    : spec_(spec), contacts_(std::make_unique<Contacts>()) {
  std::call_once(warm_up_once, WarmUpContactTables);
  if (!kBox2dTimersOff) std::abort();  // never: the reference links sim/box2d_timer.cpp in
  world_ = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  world_->SetContactListener(contacts_.get());
  const float w = F(spec.field.width), l = F(spec.field.length), t = F(spec.field.wall_thickness);
  b2Body* walls = MakeBody(*world_, b2_staticBody, b2Vec2(0.0f, 0.0f), 0.0f);
  b2PolygonShape wall;
  wall.SetAsBox(0.5f * w + t, 0.5f * t, b2Vec2(0.5f * w, -0.5f * t), 0.0f);
  AddFixture(walls, wall, 0.0, 0.2, kWall);
  wall.SetAsBox(0.5f * w + t, 0.5f * t, b2Vec2(0.5f * w, l + 0.5f * t), 0.0f);
  AddFixture(walls, wall, 0.0, 0.2, kWall);
  wall.SetAsBox(0.5f * t, 0.5f * l, b2Vec2(-0.5f * t, 0.5f * l), 0.0f);
  AddFixture(walls, wall, 0.0, 0.2, kWall);
  wall.SetAsBox(0.5f * t, 0.5f * l, b2Vec2(w + 0.5f * t, 0.5f * l), 0.0f);
  AddFixture(walls, wall, 0.0, 0.2, kWall);

  robot_ = MakeBody(*world_, b2_dynamicBody, b2Vec2(F(spawn.robot.x), F(spawn.robot.y)), F(spawn.robot.theta));
  robot_->SetLinearDamping(F(spec.robot.linear_damping));
  robot_->SetAngularDamping(F(spec.robot.angular_damping));
  b2PolygonShape robot_box;
  robot_box.SetAsBox(F(spec.robot.half_length), F(spec.robot.half_width));
  AddFixture(robot_, robot_box, spec.robot.density, 0.1, kRobot);
  robot_->SetBullet(true);

  ball_ = MakeBody(*world_, b2_dynamicBody, V(spawn.ball), 0.0f);
  ball_->SetLinearDamping(F(spec.ball.linear_damping));
  ball_->SetAngularDamping(1.0f);
  b2CircleShape ball_shape;
  ball_shape.m_radius = F(spec.ball.radius);
  AddFixture(ball_, ball_shape, spec.ball.density, spec.ball.restitution, kBall);
  ball_->SetBullet(true);

  opponent_ = MakeBody(*world_, b2_dynamicBody, V(spawn.opponent), 0.0f);
  opponent_->SetFixedRotation(true);
  b2PolygonShape opp_box;
  opp_box.SetAsBox(F(spec.opponent.half_size), F(spec.opponent.half_size));
  AddFixture(opponent_, opp_box, spec.opponent.density, 0.1, kOpponent);
}

SoccerWorld::~SoccerWorld() = default;

void SoccerWorld::Step(const core::WheelCommand& command, Vec2 opp_velocity, double dt) {
  const float half_mass = 0.5f * robot_->GetMass();
  const float half_base = F(0.5 * spec_.robot.wheel_base);
  const b2Vec2 forward = robot_->GetWorldVector(b2Vec2(1.0f, 0.0f));
  const b2Vec2 lateral = robot_->GetWorldVector(b2Vec2(0.0f, 1.0f));
  const double commands[2] = {command.left, command.right};
  const float sides[2] = {half_base, -half_base};  // left wheel at +y (local), right at -y
  for (int i = 0; i < 2; ++i) {
    const b2Vec2 wheel = robot_->GetWorldPoint(b2Vec2(0.0f, sides[i]));
    const float slip = b2Dot(robot_->GetLinearVelocityFromWorldPoint(wheel), lateral);
    robot_->ApplyLinearImpulse(-half_mass * slip * lateral, wheel, true);
    robot_->ApplyForce(F(commands[i] * spec_.robot.max_wheel_force) * forward, wheel, true);
  }
  if (spec_.opponent.at_wall == "wrap") WrapOpponent(opp_velocity);
  opponent_->SetLinearVelocity(V(opp_velocity));
  world_->Step(F(dt), spec_.episode.velocity_iterations, spec_.episode.position_iterations);
}

namespace {

// m: an opponent centre this close to the wall (beyond its half size; Box2D keeps a 1 cm skin) is at it
constexpr double kAtWall = 0.03;
constexpr double kReentry = 0.05;    // m: it re-enters this far from the other wall (beyond its half size)
constexpr double kClearance = 0.05;  // m: the re-entry waits while the robot or the ball is this near the spot

}  // namespace

void SoccerWorld::WrapOpponent(Vec2 opp_velocity) {
  if (opp_velocity.x == 0.0) return;
  const double h = spec_.opponent.half_size, w = spec_.field.width;
  const b2Vec2 at = opponent_->GetPosition();
  const bool left = opp_velocity.x < 0.0 && at.x <= h + kAtWall;
  const bool right = opp_velocity.x > 0.0 && at.x >= w - h - kAtWall;
  if (!left && !right) return;
  const double x = left ? w - h - kReentry : h + kReentry;
  // The spot must be free: the robot's and the ball's bounding circles clear the opponent's.
  const double opp_r = h * std::sqrt(2.0);
  const double robot_r = std::hypot(spec_.robot.half_length, spec_.robot.half_width);
  const b2Vec2 r = robot_->GetPosition(), b = ball_->GetPosition();
  if (std::hypot(r.x - x, r.y - at.y) < opp_r + robot_r + kClearance ||
      std::hypot(b.x - x, b.y - at.y) < opp_r + spec_.ball.radius + kClearance) {
    return;  // occupied: it waits at the wall (pinned this step)
  }
  opponent_->SetTransform(b2Vec2(F(x), at.y), 0.0f);
  ++wraps_;
  jump_x_ += static_cast<double>(opponent_->GetPosition().x) - static_cast<double>(at.x);
}

Pose SoccerWorld::Robot() const {
  const b2Vec2 p = robot_->GetPosition();
  return {p.x, p.y, robot_->GetAngle()};
}
Vec2 SoccerWorld::Ball() const { return {ball_->GetPosition().x, ball_->GetPosition().y}; }
Vec2 SoccerWorld::Opponent() const { return {opponent_->GetPosition().x, opponent_->GetPosition().y}; }
double SoccerWorld::ForwardSpeed() const {
  return b2Dot(robot_->GetLinearVelocity(), robot_->GetWorldVector(b2Vec2(1.0f, 0.0f)));
}
double SoccerWorld::YawRate() const { return robot_->GetAngularVelocity(); }
bool SoccerWorld::Collided() const { return contacts_->robot_opponent; }

bool SoccerWorld::BallInCatchZone() const {
  const b2Vec2 local = robot_->GetLocalPoint(ball_->GetPosition());
  const double front = spec_.robot.half_length;
  return local.x >= front && local.x <= front + spec_.ball.radius + spec_.robot.catch_depth &&
         std::abs(local.y) <= spec_.robot.catch_half_width;
}

}  // namespace mmrl::sim
