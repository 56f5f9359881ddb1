#include "bench/planner/mdp_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  fs::remove(dir / "P_0.mtx");
  EXPECT_EQ(ReadExplicitMdp(dir.string()).P[0].NonZeros(), 6);
  fs::remove_all(dir);
}

TEST(MdpFiles, BadFilesNameTheFileAndLine) {
  const fs::path dir = Fresh("mmrl_mdp_bad");
  WriteMdp(Tiny(), dir.string(), false);
  {
    std::ofstream out(dir / "Po_0.mtx");
    out << "%%MatrixMarket matrix coordinate real general\n% comment\n2 2 2\n1 1 0.5\n3 1 0.5\n";
  }
  try {
    ReadFactoredMdp(dir.string());
    FAIL();
  } catch (const MdpFileError& e) {
    EXPECT_NE(std::string(e.what()).find("Po_0.mtx:5: entry (3, 1) outside the 2 x 2 matrix"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(dir / "Po_0.mtx");
    out << "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 x 0.5\n";
  }
  EXPECT_THROW(ReadFactoredMdp(dir.string()), MdpFileError);
  EXPECT_THROW(ReadFactoredMdp((dir / "missing").string()), MdpFileError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mmrl::bench
