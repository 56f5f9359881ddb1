// Records as MPI messages: what is sent is what is received, field for field and bit for bit
// (the rows rank 0 writes from a received record are those the sending rank would have written),
// and a short or corrupt message is refused rather than read past its end.
#include "app/record_wire.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mmrl::app::wire {
namespace {

records::AgentRecord Sample() {
  records::AgentRecord a;
  a.name = "multi-module";
  a.description = "gated \"modules\"\n";
  a.group = "gate";
  a.gated = true;
  a.paper = records::PublishedRate{61, 100};
  a.trials = {{0xfedcba9876543210ull, "caught", true, 117, false, 0.1 + 0.2, std::nextafter(1.0, 2.0)},
              {3, "collided", false, 9, true, std::numeric_limits<double>::quiet_NaN(), -0.0}};
  a.seconds = 1.25;
  records::DiagnosticsRecord d;
  d.steps = 1000, d.correct = 560, d.confusion = {{1, 2, 3}, {4, 5, 6}, {}};
  d.latencies = {{12, false}, {300, true}};
  d.entropy_sum = 17.5, d.entropy_steps = 999, d.disagree = 42, d.costly = 7;
  a.diagnostics = d;
  a.stop = records::StopRecord{"one-module", 0.05, 100, 300, 21.5, 9, 2, true};
  return a;
}

std::string Bytes(const records::AgentRecord& a) { return Writer().Agent(a).Bytes(); }

TEST(RecordWire, AnAgentRecordRoundTripsBitForBit) {
  const records::AgentRecord a = Sample();
  const std::string bytes = Bytes(a);
  Reader r(bytes);
  const records::AgentRecord b = r.Agent();
  EXPECT_TRUE(r.Done());
  EXPECT_EQ(Bytes(b), bytes) << "encoding what was decoded gives the same bytes";
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.description, a.description);
  ASSERT_EQ(b.trials.size(), 2u);
  EXPECT_EQ(b.trials[0].seed, a.trials[0].seed);
  EXPECT_EQ(b.trials[0].final_ball_distance, 0.1 + 0.2);
  EXPECT_EQ(b.trials[0].final_opponent_distance, std::nextafter(1.0, 2.0));
  EXPECT_TRUE(std::isnan(b.trials[1].final_ball_distance));
  EXPECT_TRUE(std::signbit(b.trials[1].final_opponent_distance)) << "-0.0 stays -0.0";
  ASSERT_TRUE(b.diagnostics && b.stop && b.paper);
  EXPECT_EQ(b.diagnostics->confusion, a.diagnostics->confusion);
  EXPECT_EQ(b.diagnostics->latencies.size(), 2u);
  EXPECT_TRUE(b.diagnostics->latencies[1].censored);
  EXPECT_EQ(b.stop->baseline, "one-module");
  EXPECT_EQ(b.stop->trials, 300);
  EXPECT_EQ(b.paper->successes, 61);

  records::AgentRecord bare;
  bare.name = "fixed-stop";
  const std::string bare_bytes = Bytes(bare);
  Reader rb(bare_bytes);
  const auto c = rb.Agent();
  EXPECT_FALSE(c.diagnostics || c.stop || c.paper) << "absent parts stay absent";
}

TEST(RecordWire, SeedsTracesAndUnitsRoundTrip) {
  records::LearnSeedRecord s;
  s.index = 4, s.explored_transitions = 123456789012ull, s.heldout_transitions = 5;
  s.plans = {{"stop", "factored", "value-iteration", 12, 130, true, 1e-9, 2e-8, 1 << 20, 0.5}};
  s.cross_logloss = {{0.1, 0.2}, {0.3, 0.4}};
  records::SelfAssignmentRecord self;
  self.modules = 2, self.behaviours = 3, self.transitions = 9, self.module_transitions = {5, 4}, self.majority = {1, 2};
  self.purity = {0.8, 0.5}, self.purity_overall = 0.7, self.ari = 0.3, self.score_by_modules = {-10, -5, -6};
  self.proposals = 4, self.iterations = 17, self.truth_gain = -3.25, self.truth_evidence_gain = 1.5, self.seconds = 0.5;
  self.plans = {{"self-1", "factored", "value-iteration", 3, 4, true, 1e-7, 1e-5, 99, 0.25}};
  s.self_assignment = self;
  s.explore_seconds = 1, s.plan_seconds = 2, s.eval_seconds = 3;
  s.agents = {Sample()};
  std::vector<records::TraceRow> rows = {{7, 1, 2, 3, 4, 5, 6, 7, 2, -1, {0.25, 0.75}},
                                         {8, 0, 0, 0, 0, 0, 0, 0, 0, 0, {}}};
  const bench::UnitRow u{
      "evaluate 3 00ff:multi-module:fixed", "evaluate", 3, 11, "multi-module", "00000000000000aa", true, 2.5, 500, 7};
  const std::string bytes = Writer().Seed(s).Trace(rows).Unit(u).Bytes();
  Reader r(bytes);
  const auto s2 = r.Seed();
  const auto rows2 = r.Trace();
  const auto u2 = r.Unit();
  EXPECT_TRUE(r.Done());
  EXPECT_EQ(s2.index, 4);
  EXPECT_EQ(s2.explored_transitions, 123456789012ull);
  ASSERT_EQ(s2.plans.size(), 1u);
  EXPECT_EQ(s2.plans[0].form, "factored");
  EXPECT_EQ(s2.plans[0].nonzeros, 1 << 20);
  EXPECT_EQ(s2.cross_logloss, s.cross_logloss);
  ASSERT_TRUE(s2.self_assignment);
  EXPECT_EQ(s2.self_assignment->majority, self.majority);
  EXPECT_EQ(s2.self_assignment->score_by_modules, self.score_by_modules);
  EXPECT_EQ(s2.self_assignment->iterations, 17);
  EXPECT_EQ(s2.self_assignment->truth_gain, -3.25);
  EXPECT_EQ(s2.self_assignment->truth_evidence_gain, 1.5);
  ASSERT_EQ(s2.self_assignment->plans.size(), 1u);
  EXPECT_EQ(s2.self_assignment->plans[0].name, "self-1");
  EXPECT_FALSE(Reader(Writer().Seed(records::LearnSeedRecord{}).Bytes()).Seed().self_assignment);
  EXPECT_TRUE(s2.agents.empty()) << "a seed travels without its agents (each is a unit of its own)";
  ASSERT_EQ(rows2.size(), 2u);
  EXPECT_EQ(rows2[0].module, -1);
  EXPECT_EQ(rows2[0].gates, rows[0].gates);
  EXPECT_EQ(u2.unit, u.unit);
  EXPECT_EQ(u2.rank, 7);
  EXPECT_EQ(u2.learn_key, "00000000000000aa");
  EXPECT_TRUE(u2.adaptive);
  EXPECT_EQ(u2.trials, 500);
}

TEST(RecordWire, AShortOrCorruptMessageIsRefused) {
  const std::string bytes = Bytes(Sample());
  for (const std::size_t keep : {std::size_t{0}, std::size_t{5}, bytes.size() / 2, bytes.size() - 1}) {
    const std::string cut = bytes.substr(0, keep);
    Reader r(cut);
    EXPECT_THROW(r.Agent(), std::runtime_error) << "cut to " << keep << " bytes";
  }
  std::string huge = Writer().Text("x").Bytes();
  huge[0] = '\x7f', huge[7] = '\x7f';  // a length of about 2^63
  Reader r(huge);
  EXPECT_THROW(r.Text(), std::runtime_error);
  const std::string count = Writer().Text("a").Text("b").Text("c").Int(0).Int(1LL << 40).Bytes();  // 2^40 trials
  Reader rc(count);
  EXPECT_THROW(rc.Agent(), std::runtime_error) << "a count beyond the message's bytes";
}

// Changes one declared field of `r` (the first element of a list, a present optional) so that it
// differs from what it was.
template <class T>
void Perturb(T& v) {
  if constexpr (records::Record<T>) {
    bool done = false;
    records::ForEachField<T>([&](const char*, auto member, const records::Col&) {
      if (!done) Perturb(v.*member), done = true;
    });
  } else if constexpr (records::IsVector<T>::value) {
    if (v.empty()) v.emplace_back(); else Perturb(v.front());
  } else if constexpr (records::IsOptional<T>::value) {
    if (v) v.reset(); else v.emplace();
  } else if constexpr (std::is_same_v<T, std::string>) {
    v += "x";
  } else if constexpr (std::is_same_v<T, bool>) {
    v = !v;
  } else if constexpr (std::is_floating_point_v<T>) {
    v = std::isnan(v) ? 0.0 : v + 1;
  } else {
    v = v + 1;
  }
}

// The declaration drives the wire and the comparison: every declared field of an agent record
// (and of its trials, diagnostics and stop) is compared, and survives the wire changed.
TEST(RecordWire, EveryDeclaredFieldIsComparedAndSent) {
  const records::AgentRecord a = Sample();
  int fields = 0;
  records::ForEachField<records::AgentRecord>([&](const char* name, auto member, const records::Col&) {
    ++fields;
    records::AgentRecord b = a;
    Perturb(b.*member);
    EXPECT_FALSE(records::Same(a, b)) << "a change of field " << name << " goes unseen";
    const std::string bytes = Bytes(b);
    Reader r(bytes);
    EXPECT_TRUE(records::Same(r.Agent(), b)) << "field " << name << " did not survive the wire";
  });
  EXPECT_EQ(fields, 9);
  // Each field of the nested records too: a trial, the diagnostics, the adaptive stop.
  const auto nested = [&](auto record_tag, auto pick) {
    using R = decltype(record_tag);
    records::ForEachField<R>([&](const char* name, auto member, const records::Col&) {
      records::AgentRecord b = a;
      Perturb(pick(b).*member);
      EXPECT_FALSE(records::Same(a, b)) << "nested field " << name;
      const std::string bytes = Bytes(b);
      Reader r(bytes);
      EXPECT_TRUE(records::Same(r.Agent(), b)) << "nested field " << name;
    });
  };
  nested(records::TrialRecord{}, [](records::AgentRecord& r) -> records::TrialRecord& { return r.trials[1]; });
  nested(records::DiagnosticsRecord{},
         [](records::AgentRecord& r) -> records::DiagnosticsRecord& { return *r.diagnostics; });
  nested(records::StopRecord{}, [](records::AgentRecord& r) -> records::StopRecord& { return *r.stop; });
  nested(records::TimeToEvent{},
         [](records::AgentRecord& r) -> records::TimeToEvent& { return r.diagnostics->latencies[0]; });
}

}  // namespace
}  // namespace mmrl::app::wire
