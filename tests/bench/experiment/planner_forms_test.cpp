// The model forms and planning methods are rows of one registry: the config's planner.form takes
// the forms the learned modules can be planned in, `mmrl plan` every form, and what a row says
// (joint matrices, a sweep-only kernel, plans the holds) is what the checks decide by.
#include "bench/experiment/planner_forms.h"

#include <gtest/gtest.h>

#include "bench/experiment/experiment_config.h"

namespace mmrl::bench {
namespace {

TEST(PlannerForms, TheRegistryDecidesWhatTheConfigAndThePlannerAccept) {
  EXPECT_TRUE(IsKnownModelForm("factored"));
  EXPECT_TRUE(IsKnownModelForm("explicit"));
  EXPECT_FALSE(IsKnownModelForm("explicit-cholmod")) << "a sweep kernel of `mmrl plan`, not a learned form";
  ASSERT_NE(FindModelForm("explicit-cholmod"), nullptr);
  EXPECT_TRUE(FindModelForm("explicit-cholmod")->sweep_only);
  EXPECT_EQ(KnownModelForms(), "factored, explicit");
  EXPECT_TRUE(ModelFormNamed("explicit").joint);
  EXPECT_FALSE(ModelFormNamed("factored").joint);
  EXPECT_THROW(ModelFormNamed("dense"), std::invalid_argument);
  EXPECT_EQ(KnownPlanMethods(), "value-iteration, policy-iteration");
  EXPECT_TRUE(PlanMethodNamed("value-iteration").plans_holds);
  EXPECT_FALSE(PlanMethodNamed("policy-iteration").plans_holds);

  ExperimentConfig config;
  config.planner.form = "explicit-cholmod";
  EXPECT_THROW(config.Validate(), ParameterError);
  config.planner.form = "factored";
  config.planner.method = "policy-iteration";
  config.decisions.at_state_changes = true;
  config.eval.decision_steps = 1;
  try {
    config.Validate();
    FAIL() << "policy iteration does not plan the holds";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.Parameters().front(), "planner.method");
  }
}

}  // namespace
}  // namespace mmrl::bench
