// `mmrl identifiability` as a user meets it: the real tool, its JSON parsed (valid even where a
// figure is undefined), its refusals before any work.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <regex>
#include <string>
#include <vector>

#include "reports/subprocess.h"

namespace mmrl {
namespace {

const std::string kTool = std::string(MMRL_BINARY_DIR) + "/mmrl";
const std::string kSynthetic = std::string(MMRL_SOURCE_DIR) + "/configs/synthetic.yaml";

reports::ProgramResult Tool(std::vector<std::string> args) {
  args.insert(args.begin(), {kTool, "identifiability", kSynthetic});
  return reports::RunProgram(args);
}

TEST(IdentifiabilityCommand, JsonIsValidAndComplete) {
  // Four test episodes: some behaviour may have no test steps at all (its figures undefined).
  const auto r = Tool({"--fit-episodes", "400", "--test-episodes", "4", "--policy-trials", "20", "--json", "-j", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const YAML::Node j = YAML::Load(r.output);  // JSON is YAML; nan would not parse as a number
  EXPECT_EQ(j["behaviours"].size(), 3u);
  EXPECT_EQ(j["ceiling"]["fit_groups"].as<int>(), 16);
  EXPECT_EQ(j["ceiling"]["kl_nats_per_step"].size(), 3u);
  EXPECT_TRUE(j["ceiling"]["settled"].IsScalar());
  EXPECT_EQ(j["policy_trials"].as<int>(), 20);
  EXPECT_TRUE(j["gate_on_policy"]["mean"].IsScalar());
  EXPECT_FALSE(std::regex_search(r.output, std::regex(R"([:\[,]\s*-?(nan|inf))"))) << r.output;  // not JSON numbers
}

TEST(IdentifiabilityCommand, RefusesBadInputBeforeAnyWork) {
  const auto bad_key = Tool({"synthetic.move_prob=2"});
  EXPECT_NE(bad_key.exit_code, 0);
  EXPECT_NE(bad_key.output.find("synthetic.move_prob"), std::string::npos) << bad_key.output;
  const auto bad_option = Tool({"--heading-sectors", "65"});
  EXPECT_NE(bad_option.exit_code, 0);
  EXPECT_NE(bad_option.output.find("--heading-sectors"), std::string::npos) << bad_option.output;
  const auto too_big = Tool({"--test-episodes", "100000000", "camera.sectors=3"});
  EXPECT_NE(too_big.exit_code, 0);
  EXPECT_NE(too_big.output.find("--test-episodes"), std::string::npos) << too_big.output;
}

// --context: the laws' factors are listed in the JSON with their number of values; `none` is the
// cell and the action alone; an unknown, repeated or mixed-with-none list is refused before any work.
TEST(IdentifiabilityCommand, ContextFactorsAreListedAndChecked) {
  const std::vector<std::string> small = {
      "--fit-episodes", "100", "--test-episodes", "20", "--no-learned", "--json", "-j", "2", "--heading-sectors", "4"};
  const auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), small.begin(), small.end());
    return Tool(more);
  };
  const auto listed = with({"--context", "heading,heading-change"});
  ASSERT_EQ(listed.exit_code, 0) << listed.output;
  const YAML::Node j = YAML::Load(listed.output);
  ASSERT_EQ(j["context"].size(), 2u);
  EXPECT_EQ(j["context"][1].as<std::string>(), "heading-change");
  EXPECT_EQ(j["context_levels"].as<int>(), 16);
  const auto none = with({"--context", "none"});
  ASSERT_EQ(none.exit_code, 0) << none.output;
  EXPECT_EQ(YAML::Load(none.output)["context_levels"].as<int>(), 1);
  EXPECT_EQ(YAML::Load(with({}).output)["context"][0].as<std::string>(), "heading") << "the learner's, by default";
  for (const auto& [list, says] : std::vector<std::pair<std::string, std::string>>{
           {"moon", "unknown context factor 'moon'"},
           {"heading,heading", "--context: context factor 'heading' is listed twice"},
           {"none,heading", "--context: none stands alone"}}) {
    const auto r = with({"--context", list});
    EXPECT_NE(r.exit_code, 0) << list;
    EXPECT_NE(r.output.find(says), std::string::npos) << list << ": " << r.output;
  }
}

}  // namespace
}  // namespace mmrl
