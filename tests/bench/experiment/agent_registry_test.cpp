#include "bench/experiment/agent_registry.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace mmrl::bench {
namespace {

std::shared_ptr<core::LearnedSystem> TinySystem() {
  auto sys = std::make_shared<core::LearnedSystem>();
  sys->cells = core::CellLayout{1, 1};
  sys->map = core::ModuleMap::OnePerBehaviour({"stop", "left"});
  for (int m = 0; m < 2; ++m) {
    core::PlannedModule p;
    p.name = sys->map.Name(m);
    p.opponent = std::make_shared<const core::CategoricalModel>(core::TransitionCounts(3, 2), sys->cells, 0.5);
    p.Q = Eigen::MatrixXd::Zero(9, 2);
    sys->modules.push_back(p);
  }
  sys->pooled = sys->modules[0];
  sys->ball = sys->modules[0].opponent;
  return sys;
}

TEST(AgentRegistry, GateVariantsFixKindAndActAndReadTheRest) {
  const sim::TrialSpec spec;
  const AgentContext context{&spec, TinySystem(), nullptr, nullptr,
                             core::ActingSettings{core::GateConfig{.lambda = 7.0, .window = 11, .signal = "joint"}}};
  const struct {
    const char* name;
    const char* kind;
    const char* act;
  } variants[] = {{"likelihood-gate", "likelihood", "select"},
                  {"filter-gate", "filter", "select"},
                  {"filter-qmdp", "filter", "qmdp"},
                  {"hmm-gate", "hmm", "select"}};
  for (const auto& v : variants) {
    const AgentEntry* entry = FindAgent(v.name);
    ASSERT_NE(entry, nullptr) << v.name;
    EXPECT_TRUE(entry->reads_gate && entry->needs_learning && !entry->reads_truth) << v.name;
    EXPECT_EQ(entry->group, "gate") << v.name << " competes in best:gate";
    const auto agent = MakeAgent(v.name, context);
    const auto* gated = dynamic_cast<const core::ModuleAgent*>(agent.get());
    ASSERT_NE(gated, nullptr) << v.name;
    EXPECT_EQ(gated->GateSettings().kind, v.kind);
    EXPECT_EQ(gated->GateSettings().act, v.act);
    EXPECT_EQ(gated->GateSettings().window, 11);
    EXPECT_EQ(gated->GateSettings().signal, "joint");
  }
  // They follow multi-module in the table.
  const auto& all = Agents();
  const auto at = [&](const char* n) {
    return std::find_if(all.begin(), all.end(), [n](const AgentEntry& e) { return e.name == n; }) - all.begin();
  };
  EXPECT_EQ(at("likelihood-gate"), at("multi-module") + 1);
  EXPECT_EQ(at("filter-qmdp"), at("multi-module") + 3);
  EXPECT_EQ(at("hmm-gate"), at("multi-module") + 4);
}

}  // namespace
}  // namespace mmrl::bench
