// The house rules, checked over every include line of the source tree: arrows between folders
// point one way, and each third-party library is included only where its one user lives.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Which of our folders each folder may include (besides itself).
const std::map<std::string, std::set<std::string>> kAllowed = {
    {"common", {}},
    {"solver", {"common"}},
    {"core", {"common", "solver"}},
    {"sim", {"common", "solver", "core"}},
    {"bench/config", {"common"}},
    {"bench/runner", {"common", "solver", "core", "sim"}},
    {"bench/experiment", {"common", "solver", "core", "sim", "bench/config", "bench/runner"}},
    {"bench/planner", {"common", "solver", "bench/config"}},
    {"bench/store", {"common"}},
    {"bench/micro",
     {"common", "solver", "core", "sim", "bench/config", "bench/runner", "bench/experiment", "bench/planner",
      "bench/store"}},
    {"reports", {"common"}},
    {"app",
     {"common", "solver", "core", "sim", "bench/config", "bench/runner", "bench/experiment", "bench/planner",
      "bench/store", "reports"}},
    // Open MPI's ranks, under app/: they implement app's interfaces (app/cluster.h, record_store.h),
    // and of app only main.cpp, which makes the cluster, includes them.
    {"app/mpi",
     {"common", "solver", "core", "sim", "bench/config", "bench/runner", "bench/experiment", "bench/planner",
      "bench/store", "reports", "app"}},
};

// Third-party headers and the only folders that may include them.
const std::vector<std::pair<std::regex, std::set<std::string>>> kLibraries = {
    {std::regex(R"(^(cholmod|cs|umfpack|GraphBLAS|SuiteSparse_config)\.h$)"), {"solver"}},
    {std::regex(R"(^box2d/)"), {"sim"}},
    {std::regex(R"(^yaml-cpp/)"), {"bench/config"}},
    {std::regex(R"(^tbb/)"), {"bench/runner"}},
    {std::regex(R"(^CLI/)"), {"app"}},
    {std::regex(R"(^benchmark/)"), {"bench/micro"}},
    {std::regex(R"(^sqlite3(ext)?\.h$|^SQLiteCpp/)"), {"bench/store"}},
    {std::regex(R"(^mpi\.h$|^mpi/|^openmpi/)"), {"app/mpi"}},
};

// The folder (layer) a source path belongs to: "bench/runner", "core", ... (the longest that
// matches: app/mpi/x.cpp is in app/mpi, not app).
std::string LayerOf(const std::string& relative) {
  std::string best;
  for (const auto& [layer, allowed] : kAllowed) {
    if (relative.rfind(layer + "/", 0) == 0 && layer.size() > best.size()) best = layer;
  }
  return best;
}

struct Include {
  std::string file;
  int line;
  std::string target;
  bool quoted;
};

std::vector<Include> IncludesOf(const fs::path& root) {
  std::vector<Include> out;
  const std::regex include(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  for (const auto& top : kAllowed) {
    const fs::path dir = root / top.first;
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".h" && ext != ".cpp") continue;
      const std::string rel = fs::relative(e.path(), root).string();
      std::ifstream in(e.path());
      std::string text;
      int n = 0;
      while (std::getline(in, text)) {
        ++n;
        std::smatch m;
        if (std::regex_search(text, m, include)) out.push_back({rel, n, m[2].str(), m[1].str() == "\""});
      }
    }
  }
  return out;
}

const fs::path kRoot = MMRL_SOURCE_DIR;

TEST(Layering, NoIncludePointsUpOrSideways) {
  const auto includes = IncludesOf(kRoot);
  ASSERT_GT(includes.size(), 100u) << "did the walk find the sources under " << kRoot;
  for (const auto& inc : includes) {
    if (!inc.quoted) continue;
    const std::string from = LayerOf(inc.file), to = LayerOf(inc.target);
    ASSERT_FALSE(from.empty()) << inc.file;
    if (inc.target == "mmrl_revision.h") continue;  // generated into the build tree
    EXPECT_FALSE(to.empty()) << inc.file << ":" << inc.line << ": includes \"" << inc.target
                             << "\", which is not in a layer (include paths start at the repository root)";
    if (to.empty() || to == from) continue;
    if (inc.file == "app/main.cpp" && inc.target == "app/mpi/mpi_cluster.h") continue;  // the one factory call
    EXPECT_TRUE(kAllowed.at(from).count(to)) << inc.file << ":" << inc.line << ": " << from << " must not include "
                                             << inc.target << " (" << to << " is not below it)";
  }
}

TEST(Layering, EachLibraryStaysWithItsOneUser) {
  for (const auto& inc : IncludesOf(kRoot)) {
    for (const auto& [pattern, users] : kLibraries) {
      if (!std::regex_search(inc.target, pattern)) continue;
      EXPECT_TRUE(users.count(LayerOf(inc.file))) << inc.file << ":" << inc.line << ": includes <" << inc.target
                                                  << ">, which only " << *users.begin() << "/ may use";
    }
  }
}

TEST(Layering, SuiteSparseHeadersStayOutOfPublicSolverHeaders) {
  // core/ and everything above include solver headers; only solver's own sources and its private
  // view header may see cholmod.h.
  for (const auto& inc : IncludesOf(kRoot)) {
    if (inc.target != "cholmod.h") continue;
    const bool private_header = inc.file == "solver/cholmod_view.h";
    const bool source = inc.file.size() > 4 && inc.file.substr(inc.file.size() - 4) == ".cpp";
    EXPECT_TRUE(private_header || source) << inc.file << " includes cholmod.h in a header others include";
  }
  for (const auto& inc : IncludesOf(kRoot)) {
    if (inc.target == "solver/cholmod_view.h") {
      EXPECT_EQ(LayerOf(inc.file), "solver") << inc.file << " uses solver's private CHOLMOD view";
    }
  }
}

TEST(Layering, TheRuleSeesAViolation) {
  // The checker itself: an include from core/ up into sim/ is reported.
  EXPECT_EQ(LayerOf("core/gate.h"), "core");
  EXPECT_EQ(LayerOf("bench/runner/progress.h"), "bench/runner");
  EXPECT_FALSE(kAllowed.at("core").count(LayerOf("sim/trial.h")));
  EXPECT_FALSE(kAllowed.at("reports").count(LayerOf("bench/experiment/experiment.h")));
  EXPECT_FALSE(kAllowed.at("bench/store").count(LayerOf("app/run_record.h")));
  EXPECT_FALSE(kAllowed.at("bench/store").count(LayerOf("bench/experiment/experiment.h")));
  EXPECT_EQ(LayerOf("app/mpi/mpi_cluster.cpp"), "app/mpi");
  EXPECT_FALSE(kAllowed.at("app").count(LayerOf("app/mpi/mpi_cluster.h"))) << "app sees MPI only through app/cluster.h";
  EXPECT_FALSE(kAllowed.at("bench/experiment").count(LayerOf("app/mpi/mpi_cluster.h")));
}

}  // namespace
