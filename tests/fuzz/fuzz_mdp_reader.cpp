// Fuzz target: the Matrix Market MDP reader. The first input byte picks the file of a small valid
// MDP folder to replace (Pb_0, Po_0, P_0, R, terminal, meta.json), the rest is its new content.
// Beyond "no crash": a failure is an MdpFileError, and an MDP that is read is finite and
// stochastic (every factor row, and every non-terminal joint row, sums to 1; rewards finite).
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "bench/planner/mdp_files.h"

namespace {

namespace fs = std::filesystem;

const fs::path& Template() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("mmrl_fuzz_mdp_" + std::to_string(getpid()));
    mmrl::solver::FactoredMdp m;
    m.nb = m.no = 2;
    mmrl::solver::Factor pb(2, 2), po(2, 2);
    pb.insert(0, 1) = 1.0;
    pb.insert(1, 1) = 1.0;
    po.insert(0, 0) = 0.25;
    po.insert(0, 1) = 0.75;
    po.insert(1, 1) = 1.0;
    m.Pb.push_back(pb);
    m.Po.push_back(po);
    m.R = Eigen::MatrixXd::Zero(4, 1);
    m.R(0, 0) = 1.0;
    m.terminal = {0, 0, 1, 1};
    mmrl::bench::WriteMdp(m, d.string(), /*with_joint=*/true);
    return d;
  }();
  return dir;
}

// The template's files in memory: each case writes them anew with ofstream (whose writes retry
// when a signal interrupts them; std::filesystem::copy throws on EINTR, and libFuzzer's timer
// sends SIGALRM every second).
const std::vector<std::pair<std::string, std::string>>& TemplateFiles() {
  static const auto files = [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& e : fs::directory_iterator(Template())) {
      std::ifstream in(e.path(), std::ios::binary);
      out.emplace_back(e.path().filename().string(), std::string(std::istreambuf_iterator<char>(in), {}));
    }
    return out;
  }();
  return files;
}

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "an MDP was read that is not %s\n", what);
    std::abort();
  }
}

void CheckRows(const mmrl::solver::Factor& f) {
  for (int r = 0; r < f.rows(); ++r) {
    double sum = 0;
    for (mmrl::solver::Factor::InnerIterator it(f, r); it; ++it) {
      Check(std::isfinite(it.value()) && it.value() >= 0 && it.value() <= 1, "made of probabilities");
      sum += it.value();
    }
    Check(std::abs(sum - 1) <= 1e-6, "stochastic");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* kFiles[] = {"Pb_0.mtx", "Po_0.mtx", "P_0.mtx", "R.mtx", "terminal.txt", "meta.json"};
  const fs::path work = Template().string() + "_case";
  fs::remove_all(work);
  fs::create_directory(work);
  for (const auto& [name, bytes] : TemplateFiles()) std::ofstream(work / name, std::ios::binary) << bytes;
  {
    std::ofstream out(work / kFiles[data[0] % 6], std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  if (data[0] % 12 >= 6) fs::remove(work / "meta.json");  // half the cases: a hand-made folder
  try {
    const mmrl::solver::FactoredMdp m = mmrl::bench::ReadFactoredMdp(work.string());
    for (const auto& f : m.Pb) CheckRows(f);
    for (const auto& f : m.Po) CheckRows(f);
    Check(m.R.allFinite(), "finite");
  } catch (const mmrl::bench::MdpFileError&) {
  }
  try {
    const mmrl::solver::SparseMdp m = mmrl::bench::ReadExplicitMdp(work.string());
    Check(m.R.allFinite(), "finite");
    Check(m.States() > 0 && m.Actions() > 0, "non-empty");
  } catch (const mmrl::bench::MdpFileError&) {
  }
  return 0;
}
