// `mmrl ladder` as a user meets it: the real tool on a small budget writes its table, CSV, JSON
// (parsed) and figure, one row per declared rung; bad input is refused before any work.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bench/experiment/ladder.h"
#include "reports/subprocess.h"

namespace mmrl {
namespace {

namespace fs = std::filesystem;

const std::string kTool = std::string(MMRL_BINARY_DIR) + "/mmrl";
const std::string kSmoke = std::string(MMRL_SOURCE_DIR) + "/configs/smoke.yaml";

reports::ProgramResult Ladder(std::vector<std::string> args) {
  args.insert(args.begin(), {kTool, "ladder", kSmoke});
  return reports::RunProgram(args);
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(LadderCommand, WritesOneRowPerRungInEveryFile) {
  const fs::path dir = fs::temp_directory_path() / ("mmrl_ladder_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const auto r = Ladder({"--fit-episodes", "200", "--test-episodes", "60", "-j", "2", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::size_t rungs = bench::LadderRungs().size();
  const std::string md = Read(dir / "ladder.md");
  for (const auto& rung : bench::LadderRungs())
    EXPECT_NE(md.find("| " + std::string(rung.name) + " |"), std::string::npos) << rung.name;
  const std::string csv = Read(dir / "ladder.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), rungs + 1);
  const YAML::Node j = YAML::LoadFile((dir / "ladder.json").string());
  ASSERT_EQ(j["rungs"].size(), rungs);
  EXPECT_EQ(j["heading_sectors"].as<int>(), 8);
  EXPECT_TRUE(j["rungs"][rungs - 1]["reference"].as<bool>());
  EXPECT_TRUE(j["rungs"][1]["ceiling"]["filter_accuracy_within_period"]["mean"].IsScalar());
  EXPECT_FALSE(fs::exists(dir / "INCOMPLETE.txt"));
  if (r.output.find("no figure") == std::string::npos) EXPECT_TRUE(fs::exists(dir / "ladder.png"));
  fs::remove_all(dir);
}

TEST(LadderCommand, RefusesBadInputBeforeAnyWork) {
  const auto bad_key = Ladder({"camera.sectors=0"});
  EXPECT_NE(bad_key.exit_code, 0);
  EXPECT_NE(bad_key.output.find("camera.sectors"), std::string::npos) << bad_key.output;
  const auto one_sector = Ladder({"--heading-sectors", "1"});
  EXPECT_NE(one_sector.exit_code, 0);
  EXPECT_NE(one_sector.output.find("--heading-sectors"), std::string::npos) << one_sector.output;
  const auto bad_rung = Ladder({"--rungs", "heading,bogus"});
  EXPECT_NE(bad_rung.exit_code, 0);
  EXPECT_NE(bad_rung.output.find("--rungs: 'bogus' is not a rung"), std::string::npos) << bad_rung.output;
  const fs::path mine = fs::temp_directory_path() / ("mmrl_ladder_not_ours_" + std::to_string(getpid()));
  fs::create_directories(mine);
  std::ofstream(mine / "thesis.tex") << "mine";
  const auto not_ours = Ladder({"--out", mine.string()});
  EXPECT_NE(not_ours.exit_code, 0);
  EXPECT_NE(not_ours.output.find("--out"), std::string::npos) << not_ours.output;
  EXPECT_EQ(Read(mine / "thesis.tex"), "mine");
  fs::remove_all(mine);
  const auto synthetic =
      reports::RunProgram({kTool, "ladder", std::string(MMRL_SOURCE_DIR) + "/configs/synthetic.yaml"});
  EXPECT_NE(synthetic.exit_code, 0);
  EXPECT_NE(synthetic.output.find("camera.heading_sectors"), std::string::npos) << synthetic.output;
}

}  // namespace
}  // namespace mmrl
