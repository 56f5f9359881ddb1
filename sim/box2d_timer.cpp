// Box2D times every b2World::Step for its profile (b2Profile: about eight b2Timer readings of
// gettimeofday per step, in b2World::Step and b2World::Solve), and nothing in mmrl reads that
// profile. On these virtual machines (clocksource kvm-clock) the readings took about 45% of a
// physics step (perf, bench/micro/agent_loop_bench.cpp). Debian's libbox2d calls its b2Timer
// members through the PLT, so these definitions, linked into the executable, take their place:
// the timers read 0 and cost nothing. The simulation does not read the timers, so every result is
// the same (the golden tests), and tests/sim/box2d_timer_test.cpp checks the definitions are the
// ones in force. SoccerWorld references kBox2dTimersOff, which pulls this file out of the static
// library into every program that simulates.
#include <box2d/b2_timer.h>

namespace mmrl::sim {
extern const bool kBox2dTimersOff = true;
}  // namespace mmrl::sim

b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}

void b2Timer::Reset() {}

float b2Timer::GetMilliseconds() const { return 0.0f; }
