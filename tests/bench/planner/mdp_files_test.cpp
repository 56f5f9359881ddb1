#include "bench/planner/mdp_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "solver/value_iteration.h"

namespace mmrl::bench {
namespace {

namespace fs = std::filesystem;

fs::path Fresh(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  return dir;
}

// nb = 2, no = 2, one action: the ball moves 0 -> 1 surely, the opponent stays; (1, *) is terminal.
solver::FactoredMdp Tiny() {
  solver::FactoredMdp m;
  m.nb = m.no = 2;
  solver::Factor pb(2, 2), po(2, 2);
  pb.insert(0, 1) = 1.0;
  pb.insert(1, 1) = 1.0;
  po.insert(0, 0) = 0.25;
  po.insert(0, 1) = 0.75;
  po.insert(1, 1) = 1.0;
  m.Pb.push_back(pb);
  m.Po.push_back(po);
  m.R = Eigen::MatrixXd::Zero(4, 1);
  m.R(0, 0) = 1.0;
  m.R(1, 0) = 0.5;
  m.terminal = {0, 0, 1, 1};
  return m;
}

TEST(MdpFiles, WrittenModelsReadBackExactlyInBothForms) {
  const fs::path dir = Fresh("mmrl_mdp_roundtrip");
  const solver::FactoredMdp m = Tiny();
  WriteMdp(m, dir.string(), /*with_joint=*/true);
  const solver::FactoredMdp f = ReadFactoredMdp(dir.string());
  EXPECT_EQ(f.nb, 2);
  EXPECT_EQ(f.no, 2);
  EXPECT_EQ(f.R, m.R);
  EXPECT_EQ(f.terminal, m.terminal);
  EXPECT_EQ(f.Po[0].coeff(0, 1), 0.75);
  const solver::SparseMdp e = ReadExplicitMdp(dir.string());
  ASSERT_EQ(e.P.size(), 1u);
  EXPECT_EQ(e.P[0].NonZeros(), 6);  // kron of 2 x 3 entries
  const solver::ValueIterationConfig config{0.9, 1e-12, 1000};
  const auto vf = solver::ValueIteration(f, config), ve = solver::ValueIteration(e, config);
  EXPECT_LT((vf.V - ve.V).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_DOUBLE_EQ(vf.V[0], 1.0);  // one step into the terminal row
  // Without the joint files the explicit form is built from the factors: the same model.
  WriteMdp(m, dir.string(), /*with_joint=*/false);
  EXPECT_FALSE(fs::exists(dir / "P_0.mtx"));
  EXPECT_EQ(ReadExplicitMdp(dir.string()).P[0].NonZeros(), 6);
  fs::remove_all(dir);
}

TEST(MdpFiles, BadFilesNameTheFileAndLine) {
  const fs::path dir = Fresh("mmrl_mdp_bad");
  WriteMdp(Tiny(), dir.string(), false);
  fs::remove(dir / "meta.json");  // edited by hand below: the checks here are the files' own
  {
    std::ofstream out(dir / "Po_0.mtx");
    out << "%%MatrixMarket matrix coordinate real general\n% comment\n2 2 2\n1 1 0.5\n3 1 0.5\n";
  }
  try {
    ReadFactoredMdp(dir.string());
    FAIL();
  } catch (const MdpFileError& e) {
    EXPECT_NE(std::string(e.what()).find("Po_0.mtx:5: entry (3, 1) outside the 2 x 2 matrix"), std::string::npos)
        << e.what();
  }
  {
    std::ofstream out(dir / "Po_0.mtx");
    out << "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 x 0.5\n";
  }
  EXPECT_THROW(ReadFactoredMdp(dir.string()), MdpFileError);
  EXPECT_THROW(ReadFactoredMdp((dir / "missing").string()), MdpFileError);
  fs::remove_all(dir);
}

void Write(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

// The message of the MdpFileError that reading `dir` in `form` throws ("" when none is thrown).
std::string RefusalOf(const fs::path& dir, bool factored = true) {
  try {
    if (factored) {
      ReadFactoredMdp(dir.string());
    } else {
      ReadExplicitMdp(dir.string());
    }
  } catch (const MdpFileError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kBanner = "%%MatrixMarket matrix coordinate real general\n";

TEST(MdpFiles, RefusesValuesThatAreNotProbabilitiesOrFiniteRewards) {
  const fs::path dir = Fresh("mmrl_mdp_values");
  struct Case {
    const char* file;
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"Po_0.mtx", std::string(kBanner) + "2 2 3\n1 1 nan\n1 2 0.75\n2 2 1\n",
       "Po_0.mtx:3: expected a probability in [0, 1], got 1 1 nan"},
      {"Po_0.mtx", std::string(kBanner) + "2 2 3\n1 1 inf\n1 2 0.75\n2 2 1\n", "Po_0.mtx:3: expected a probability"},
      {"Po_0.mtx", std::string(kBanner) + "2 2 3\n1 1 -0.25\n1 2 1.25\n2 2 1\n",
       "Po_0.mtx:3: expected a probability in [0, 1], got 1 1 -0.25"},
      {"Po_0.mtx", std::string(kBanner) + "2 2 3\n1 1 0.25\n1 2 0.70\n2 2 1\n",
       "Po_0.mtx: row 1 sums to 0.95, expected 1"},
      {"Pb_0.mtx", std::string(kBanner) + "2 2 1\n1 2 1\n",
       "Pb_0.mtx: row 2 sums to 0, expected 1 (within 1e-06; it has no entries)"},
      {"R.mtx", "%%MatrixMarket matrix array real general\n4 1\n1\nnan\n0\n0\n",
       "R.mtx:4: expected a finite reward, got nan"},
      {"R.mtx", "%%MatrixMarket matrix array real general\n4 1\n1\n-inf\n0\n0\n", "R.mtx:4: expected a finite reward"},
      {"R.mtx", "%%MatrixMarket matrix array real general\n4 1\n1\n0\n0\n0\n7\n",
       "R.mtx:7: more values than S x A = 4"},
      {"Po_0.mtx", std::string(kBanner) + "2 2 3\n1 1 0.25\n1 2 0.75\n2 2 1\n2 1 0\n",
       "Po_0.mtx:6: more entries than the 3"},
  };
  for (const Case& c : cases) {
    fs::remove_all(dir);
    WriteMdp(Tiny(), dir.string(), false);
    ASSERT_EQ(RefusalOf(dir), "");  // the tiny model itself is good
    fs::remove(dir / "meta.json");  // a hand-edited folder: the checks here are the values'
    Write(dir / c.file, c.text);
    const std::string got = RefusalOf(dir);
    EXPECT_NE(got.find(c.expected), std::string::npos) << c.file << ": " << got;
    EXPECT_NE(RefusalOf(dir, /*factored=*/false), "") << c.file;
  }
  fs::remove_all(dir);
}

TEST(MdpFiles, RefusesSizesBeyondIndicesOrTheFileBeforeAllocating) {
  const fs::path dir = Fresh("mmrl_mdp_sizes");
  struct Case {
    const char* po;
    const char* pb;
    std::string expected;
  };
  const std::vector<Case> cases = {
      // 65536 x 65536 = 2^32 states wrapped to 0 in an int, then crashed.
      {"65536 65536 1\n1 1 1\n", "65536 65536 1\n1 1 1\n",
       "Pb of 65536 x 65536 and Po of 65536 x 65536 give 4294967296 states; the solvers address at most 2147483647"},
      {"3000000000 3000000000 1\n1 1 1\n", nullptr,
       "Po_0.mtx:3: expected 1 to 2147483647 rows and columns, got 3000000000 x 3000000000"},
      {"3000000 3000000 4000000000000\n1 1 1\n", nullptr,
       "Po_0.mtx:3: declares 4000000000000 entries, but the 6 bytes after the header hold at most 2"},
      {"2 2 5\n1 1 1\n", nullptr, "expected 0 to rows x cols = 4 nonzeros, got 5"},
      {"99999999999999999999 2 1\n1 1 1\n", nullptr, "Po_0.mtx:3: expected 'rows cols nonzeros' (three whole numbers)"},
      {"2 2 -1\n", nullptr, "expected 0 to rows x cols = 4 nonzeros, got -1"},
  };
  for (const Case& c : cases) {
    fs::remove_all(dir);
    WriteMdp(Tiny(), dir.string(), false);
    fs::remove(dir / "meta.json");
    Write(dir / "Po_0.mtx", std::string(kBanner) + "% hand-made\n" + c.po);
    if (c.pb) Write(dir / "Pb_0.mtx", std::string(kBanner) + "% hand-made\n" + c.pb);
    const std::string got = RefusalOf(dir);
    EXPECT_NE(got.find(c.expected), std::string::npos) << c.po << ": " << got;
  }
  // R's header matches a large S, but the file cannot hold S x A values: refused before R is allocated.
  fs::remove_all(dir);
  WriteMdp(Tiny(), dir.string(), false);
  fs::remove(dir / "meta.json");
  std::string identity = std::string(kBanner) + "5000 5000 5000\n";
  for (int b = 1; b <= 5000; ++b) identity += std::to_string(b) + " " + std::to_string(b) + " 1\n";
  Write(dir / "Pb_0.mtx", identity);
  Write(dir / "R.mtx", "%%MatrixMarket matrix array real general\n10000 1\n0\n0\n0\n0\n");
  EXPECT_NE(RefusalOf(dir).find("R.mtx:2: S x A = 10000 values, but the 8 bytes after the header hold at most 5"),
            std::string::npos)
      << RefusalOf(dir);
  fs::remove_all(dir);
}

TEST(MdpFiles, AnExportReplacesAnOlderOneWholeAndMixedFoldersAreRefused) {
  const fs::path dir = Fresh("mmrl_mdp_whole");
  WriteMdp(Tiny(), dir.string(), /*with_joint=*/true);
  ASSERT_TRUE(fs::exists(dir / "P_0.mtx"));
  // A second export without the joint matrices leaves none of the first one's files.
  solver::FactoredMdp other = Tiny();
  other.R(0, 0) = 2.0;
  WriteMdp(other, dir.string(), /*with_joint=*/false);
  EXPECT_FALSE(fs::exists(dir / "P_0.mtx"));
  EXPECT_FALSE(fs::exists(dir.string() + ".writing"));
  EXPECT_EQ(ReadExplicitMdp(dir.string()).R(0, 0), 2.0);
  // A stale joint matrix copied back beside it: the explicit reader would solve one model's
  // transitions with another's rewards, so it is refused.
  const fs::path old = Fresh("mmrl_mdp_whole_old");
  WriteMdp(Tiny(), old.string(), true);
  fs::copy_file(old / "P_0.mtx", dir / "P_0.mtx");
  EXPECT_NE(RefusalOf(dir, false).find("P_0.mtx: not part of this model"), std::string::npos) << RefusalOf(dir, false);
  fs::remove(dir / "P_0.mtx");
  // A factor rewritten by hand (another size than meta.json records).
  Write(dir / "Po_0.mtx", std::string(kBanner) + "2 2 3\n1 1 0.5\n1 2 0.5\n2 2 1\n");
  EXPECT_NE(RefusalOf(dir).find("Po_0.mtx: 74 bytes, but"), std::string::npos) << RefusalOf(dir);
  // An extra action's opponent factor, a missing joint matrix.
  fs::copy_file(old / "Po_0.mtx", old / "Po_1.mtx");
  EXPECT_NE(RefusalOf(old).find("Po_1.mtx: one action too many"), std::string::npos) << RefusalOf(old);
  fs::remove(old / "Po_1.mtx");
  ASSERT_EQ(RefusalOf(old, false), "");
  // An export refuses a folder that is not an MDP folder, before writing anything.
  const fs::path notes = Fresh("mmrl_mdp_notes");
  fs::create_directories(notes);
  Write(notes / "thesis.tex", "precious");
  EXPECT_THROW(CheckMdpOutput(notes.string()), MdpFileError);
  EXPECT_THROW(WriteMdp(Tiny(), notes.string(), false), MdpFileError);
  EXPECT_TRUE(fs::exists(notes / "thesis.tex"));
  EXPECT_FALSE(fs::exists(notes / "Pb_0.mtx"));
  // A project that happens to hold a meta.json is not an MDP folder, nor is an MDP folder with
  // other files in it: neither is replaced.
  Write(notes / "meta.json", "{\"name\": \"my project\"}");
  EXPECT_THROW(WriteMdp(Tiny(), notes.string(), false), MdpFileError);
  fs::copy_file(notes / "thesis.tex", dir / "thesis.tex");
  EXPECT_THROW(WriteMdp(Tiny(), dir.string(), false), MdpFileError);
  EXPECT_TRUE(fs::exists(dir / "thesis.tex") && fs::exists(notes / "thesis.tex"));
  fs::remove(dir / "thesis.tex");
  // A trailing separator names the same folder (once it made the sibling inside the target).
  WriteMdp(Tiny(), dir.string() + "/", false);
  EXPECT_EQ(RefusalOf(dir), "");
  for (const auto& e : fs::directory_iterator(dir.parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(".mmrl-"), std::string::npos) << "left behind: " << e.path();
  }
  // The current folder and its parents are never replaced.
  const fs::path here = fs::current_path();
  fs::current_path(dir);
  EXPECT_THROW(CheckMdpOutput("."), MdpFileError);
  EXPECT_THROW(CheckMdpOutput(".."), MdpFileError);
  fs::current_path(here);
  for (const auto& d : {dir, old, notes}) fs::remove_all(d);
}

}  // namespace
}  // namespace mmrl::bench
