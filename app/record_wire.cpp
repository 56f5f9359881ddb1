#include "app/record_wire.h"

#include <cstring>

namespace mmrl::app::wire {
namespace {

template <class T>
void Put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

}  // namespace

Writer& Writer::Int(std::int64_t v) {
  Put(out_, v);
  return *this;
}

Writer& Writer::Real(double v) {
  Put(out_, v);
  return *this;
}

Writer& Writer::Text(const std::string& s) {
  Int(static_cast<std::int64_t>(s.size()));
  out_ += s;
  return *this;
}

Writer& Writer::Agent(const reports::AgentRecord& a) {
  Text(a.name).Text(a.description).Text(a.group).Int(a.gated).Int(a.paper.has_value());
  if (a.paper) Int(a.paper->successes).Int(a.paper->trials);
  Int(static_cast<std::int64_t>(a.trials.size()));
  for (const auto& t : a.trials) {
    Int(static_cast<std::int64_t>(t.seed)).Text(t.outcome).Int(t.success).Int(t.steps).Int(t.collided);
    Real(t.final_ball_distance).Real(t.final_opponent_distance);
  }
  Real(a.seconds).Int(a.diagnostics.has_value());
  if (const auto& d = a.diagnostics) {
    Int(d->steps).Int(d->correct).Int(static_cast<std::int64_t>(d->confusion.size()));
    for (const auto& row : d->confusion) {
      Int(static_cast<std::int64_t>(row.size()));
      for (const long v : row) Int(v);
    }
    Int(static_cast<std::int64_t>(d->latencies.size()));
    for (const auto& l : d->latencies) Int(l.time).Int(l.censored);
    Real(d->entropy_sum).Int(d->entropy_steps).Int(d->disagree).Int(d->costly);
  }
  Int(a.stop.has_value());
  if (const auto& s = a.stop) {
    Text(s->baseline)
        .Real(s->alpha)
        .Int(s->block)
        .Int(s->trials)
        .Real(s->e_value)
        .Int(s->agent_wins)
        .Int(s->baseline_wins);
    Int(s->decided);
  }
  return *this;
}

Writer& Writer::Plan(const reports::PlanRecord& p) {
  Text(p.name).Text(p.form).Text(p.method).Int(p.iterations).Int(p.sweeps).Int(p.converged).Real(p.residual);
  return Real(p.error_bound).Int(p.nonzeros).Real(p.seconds);
}

Writer& Writer::Seed(const reports::LearnSeedRecord& s) {
  Int(s.index)
      .Int(static_cast<std::int64_t>(s.explored_transitions))
      .Int(static_cast<std::int64_t>(s.heldout_transitions));
  Int(static_cast<std::int64_t>(s.plans.size()));
  for (const auto& p : s.plans) Plan(p);
  Int(static_cast<std::int64_t>(s.cross_logloss.size()));
  for (const auto& row : s.cross_logloss) {
    Int(static_cast<std::int64_t>(row.size()));
    for (const double v : row) Real(v);
  }
  Int(s.self_assignment.has_value());
  if (const auto& a = s.self_assignment) {
    Int(a->modules).Int(a->behaviours).Int(static_cast<std::int64_t>(a->transitions));
    for (const auto* v : {&a->module_transitions, &a->purity, &a->score_by_modules}) {
      Int(static_cast<std::int64_t>(v->size()));
      for (const double x : *v) Real(x);
    }
    Int(static_cast<std::int64_t>(a->majority.size()));
    for (const int m : a->majority) Int(m);
    Real(a->purity_overall)
        .Real(a->ari)
        .Int(a->proposals)
        .Int(a->iterations)
        .Real(a->truth_gain)
        .Real(a->truth_evidence_gain);
    Real(a->seconds);
    Int(static_cast<std::int64_t>(a->plans.size()));
    for (const auto& p : a->plans) Plan(p);
  }
  return Real(s.explore_seconds).Real(s.plan_seconds).Real(s.eval_seconds);
}

Writer& Writer::Trace(const std::vector<reports::TraceRow>& rows) {
  Int(static_cast<std::int64_t>(rows.size()));
  for (const auto& r : rows) {
    Int(r.step)
        .Real(r.robot_x)
        .Real(r.robot_y)
        .Real(r.robot_theta)
        .Real(r.ball_x)
        .Real(r.ball_y)
        .Real(r.opp_x)
        .Real(r.opp_y);
    Int(r.behaviour).Int(r.module).Int(static_cast<std::int64_t>(r.gates.size()));
    for (const double g : r.gates) Real(g);
  }
  return *this;
}

Writer& Writer::Unit(const bench::UnitRow& u) {
  Text(u.unit).Text(u.kind).Int(u.learn_seed).Int(u.point).Text(u.agent).Text(u.learn_key).Int(u.adaptive);
  return Real(u.seconds).Int(u.trials).Int(u.rank);
}

std::int64_t Reader::Int() {
  if (in_.size() - at_ < sizeof(std::int64_t)) throw std::runtime_error("wire: message too short");
  std::int64_t v;
  std::memcpy(&v, in_.data() + at_, sizeof v);
  at_ += sizeof v;
  return v;
}

double Reader::Real() {
  if (in_.size() - at_ < sizeof(double)) throw std::runtime_error("wire: message too short");
  double v;
  std::memcpy(&v, in_.data() + at_, sizeof v);
  at_ += sizeof v;
  return v;
}

std::string Reader::Text() {
  const std::int64_t n = Int();
  if (n < 0 || static_cast<std::size_t>(n) > in_.size() - at_) throw std::runtime_error("wire: bad text length");
  std::string s = in_.substr(at_, static_cast<std::size_t>(n));
  at_ += static_cast<std::size_t>(n);
  return s;
}

namespace {
// A count read from a message: never more elements than bytes left (so a corrupt count cannot
// make us allocate without bound).
std::size_t Count(Reader& r, std::size_t left) {
  const std::int64_t n = r.Int();
  if (n < 0 || static_cast<std::size_t>(n) > left) throw std::runtime_error("wire: bad count");
  return static_cast<std::size_t>(n);
}
}  // namespace

reports::AgentRecord Reader::Agent() {
  reports::AgentRecord a;
  a.name = Text();
  a.description = Text();
  a.group = Text();
  a.gated = Int() != 0;
  if (Int() != 0) {
    reports::PublishedRate p;
    p.successes = static_cast<long>(Int());
    p.trials = static_cast<long>(Int());
    a.paper = p;
  }
  a.trials.resize(Count(*this, in_.size() - at_));
  for (auto& t : a.trials) {
    t.seed = static_cast<std::uint64_t>(Int());
    t.outcome = Text();
    t.success = Int() != 0;
    t.steps = static_cast<int>(Int());
    t.collided = Int() != 0;
    t.final_ball_distance = Real();
    t.final_opponent_distance = Real();
  }
  a.seconds = Real();
  if (Int() != 0) {
    reports::DiagnosticsRecord d;
    d.steps = static_cast<long>(Int());
    d.correct = static_cast<long>(Int());
    d.confusion.resize(Count(*this, in_.size() - at_));
    for (auto& row : d.confusion) {
      row.resize(Count(*this, in_.size() - at_));
      for (long& v : row) v = static_cast<long>(Int());
    }
    d.latencies.resize(Count(*this, in_.size() - at_));
    for (auto& l : d.latencies) {
      l.time = static_cast<int>(Int());
      l.censored = Int() != 0;
    }
    d.entropy_sum = Real();
    d.entropy_steps = static_cast<long>(Int());
    d.disagree = static_cast<long>(Int());
    d.costly = static_cast<long>(Int());
    a.diagnostics = std::move(d);
  }
  if (Int() != 0) {
    reports::StopRecord s;
    s.baseline = Text();
    s.alpha = Real();
    s.block = static_cast<int>(Int());
    s.trials = static_cast<int>(Int());
    s.e_value = Real();
    s.agent_wins = static_cast<long>(Int());
    s.baseline_wins = static_cast<long>(Int());
    s.decided = Int() != 0;
    a.stop = s;
  }
  return a;
}

reports::PlanRecord Reader::Plan() {
  reports::PlanRecord p;
  p.name = Text();
  p.form = Text();
  p.method = Text();
  p.iterations = static_cast<int>(Int());
  p.sweeps = static_cast<int>(Int());
  p.converged = Int() != 0;
  p.residual = Real();
  p.error_bound = Real();
  p.nonzeros = static_cast<long>(Int());
  p.seconds = Real();
  return p;
}

reports::LearnSeedRecord Reader::Seed() {
  reports::LearnSeedRecord s;
  s.index = static_cast<int>(Int());
  s.explored_transitions = static_cast<std::uint64_t>(Int());
  s.heldout_transitions = static_cast<std::uint64_t>(Int());
  s.plans.resize(Count(*this, in_.size() - at_));
  for (auto& p : s.plans) p = Plan();
  s.cross_logloss.resize(Count(*this, in_.size() - at_));
  for (auto& row : s.cross_logloss) {
    row.resize(Count(*this, in_.size() - at_));
    for (double& v : row) v = Real();
  }
  if (Int() != 0) {
    reports::SelfAssignmentRecord a;
    a.modules = static_cast<int>(Int());
    a.behaviours = static_cast<int>(Int());
    a.transitions = static_cast<std::uint64_t>(Int());
    for (auto* v : {&a.module_transitions, &a.purity, &a.score_by_modules}) {
      v->resize(Count(*this, in_.size() - at_));
      for (double& x : *v) x = Real();
    }
    a.majority.resize(Count(*this, in_.size() - at_));
    for (int& m : a.majority) m = static_cast<int>(Int());
    a.purity_overall = Real();
    a.ari = Real();
    a.proposals = static_cast<int>(Int());
    a.iterations = static_cast<int>(Int());
    a.truth_gain = Real();
    a.truth_evidence_gain = Real();
    a.seconds = Real();
    a.plans.resize(Count(*this, in_.size() - at_));
    for (auto& p : a.plans) p = Plan();
    s.self_assignment = std::move(a);
  }
  s.explore_seconds = Real();
  s.plan_seconds = Real();
  s.eval_seconds = Real();
  return s;
}

std::vector<reports::TraceRow> Reader::Trace() {
  std::vector<reports::TraceRow> rows(Count(*this, in_.size() - at_));
  for (auto& r : rows) {
    r.step = static_cast<int>(Int());
    r.robot_x = Real();
    r.robot_y = Real();
    r.robot_theta = Real();
    r.ball_x = Real();
    r.ball_y = Real();
    r.opp_x = Real();
    r.opp_y = Real();
    r.behaviour = static_cast<int>(Int());
    r.module = static_cast<int>(Int());
    r.gates.resize(Count(*this, in_.size() - at_));
    for (double& g : r.gates) g = Real();
  }
  return rows;
}

bench::UnitRow Reader::Unit() {
  bench::UnitRow u;
  u.unit = Text();
  u.kind = Text();
  u.learn_seed = static_cast<int>(Int());
  u.point = static_cast<int>(Int());
  u.agent = Text();
  u.learn_key = Text();
  u.adaptive = Int() != 0;
  u.seconds = Real();
  u.trials = static_cast<long>(Int());
  u.rank = static_cast<int>(Int());
  return u;
}

}  // namespace mmrl::app::wire
