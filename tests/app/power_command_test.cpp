#include "app/power_command.h"

#include <gtest/gtest.h>
#include <CLI/CLI.hpp>

#include <string>

namespace mmrl::app {
namespace {

// Parses `args` as `mmrl power ...` would; throws what CLI11 throws.
PowerRequest Parse(const std::string& args) {
  CLI::App app;
  PowerRequest request;
  AddPowerCommand(app, request);
  app.parse("power " + args, false);
  return request;
}

// The option a CLI11 error names, or "" when parsing succeeds.
std::string ErrorOf(const std::string& args) {
  try {
    Parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(PowerCommand, PrintsBothFormulasForTwoArms) {
  const PowerRequest r = Parse("--p1 0.5 --p2 0.61");
  EXPECT_EQ(r.power, 0.8);
  EXPECT_EQ(r.alpha, 0.05);
  const std::string text = PowerReport(r);
  EXPECT_NE(text.find("   320 trials per arm (640 in all)  normal approximation"), std::string::npos) << text;
  EXPECT_NE(text.find("   338 trials per arm (676 in all)  Fleiss's continuity correction"), std::string::npos) << text;
  EXPECT_NE(text.find("power 0.8, alpha 0.05 two-sided"), std::string::npos) << text;
}

TEST(PowerCommand, JsonAndOptions) {
  const std::string json = PowerReport(Parse("--p1 0.5 --p2 0.75 --power 0.9 --json"));
  EXPECT_NE(json.find("\"n_normal\": 76.707, \"trials_per_arm\": 77"), std::string::npos) << json;
  EXPECT_EQ(json.front(), '{');
  const std::string one = PowerReport(Parse("--p1 0.5 --p2 0.61 --one-sided --alpha 0.1 --json"));
  EXPECT_NE(one.find("\"two_sided\": false"), std::string::npos) << one;
}

TEST(PowerCommand, PairedUsesTheDiscordantShare) {
  const std::string text = PowerReport(Parse("--p1 0.6 --p2 0.5 --paired --discordant 0.2"));
  EXPECT_NE(text.find("   155 pairs  Connor's normal approximation"), std::string::npos) << text;
  EXPECT_NE(text.find("A alone succeeds 0.15, B alone 0.05"), std::string::npos) << text;
  EXPECT_NE(text.find("the exact McNemar test has power 0."), std::string::npos) << text;
  EXPECT_NE(text.find("pairs  the fewest at which the exact McNemar test reaches power 0.8"), std::string::npos)
      << text;
  const std::string json = PowerReport(Parse("--p1 0.6 --p2 0.5 --paired --discordant 0.2 --json"));
  EXPECT_NE(json.find("\"pairs\": 155"), std::string::npos) << json;
}

TEST(PowerCommand, RefusesBadInputNamingTheOption) {
  EXPECT_EQ(ErrorOf("--p1 0.5 --p2 0.61"), "");
  EXPECT_NE(ErrorOf("--p1 0 --p2 0.61").find("--p1"), std::string::npos);
  EXPECT_NE(ErrorOf("--p1 0.5 --p2 1").find("--p2"), std::string::npos);
  EXPECT_NE(ErrorOf("--p1 0.5 --p2 abc").find("--p2"), std::string::npos);
  EXPECT_NE(ErrorOf("--p1 0.5 --p2 0.5").find("must differ"), std::string::npos);
  EXPECT_NE(ErrorOf("--p1 0.5 --p2 0.61 --power 1").find("--power"), std::string::npos);
  EXPECT_NE(ErrorOf("--p1 0.5 --p2 0.61 --alpha 0").find("--alpha"), std::string::npos);
  EXPECT_NE(ErrorOf("--p2 0.61").find("--p1"), std::string::npos) << "required";
  EXPECT_NE(ErrorOf("--p1 0.5 --p2 0.61 --paired").find("--discordant"), std::string::npos);
  EXPECT_NE(ErrorOf("--p1 0.5 --p2 0.61 --discordant 0.2").find("--paired"), std::string::npos);
  EXPECT_NE(ErrorOf("--p1 0.6 --p2 0.5 --paired --discordant 0.05").find("--discordant"), std::string::npos);
}

}  // namespace
}  // namespace mmrl::app
