// What self module assignment costs (issue 18's goal: its learning stage at most 2x the supervised
// one's). Each case runs learning seed 0's whole learning stage, explore (fitted and held-out
// episodes) then fit and plan, with learn.assignment: self (the stream kept, modules created,
// and those planned besides the labelled ones) and supervised, alternately in the same run;
// ratio = supervised time / self time, target >= 0.5.
#include <string>
#include <vector>

#include "bench/experiment/stages.h"
#include "bench/micro/ratio_main.h"

namespace mmrl {
namespace {

bench::ExperimentConfig Config(const std::string& file, const std::string& assignment) {
  return bench::LoadExperimentConfig(std::string(MMRL_SOURCE_DIR) + "/configs/" + file,
                                     {"learn.assignment=" + assignment});
}

long Learn(const bench::ExperimentConfig& config) {
  const bench::RunOptions options{0, false};
  const bench::ExploredSeed explored = bench::ExploreSeed(config, 0, options);
  const bench::LearnedSeed learned = bench::LearnSeed(explored, config, options);
  benchmark::DoNotOptimize(learned.system.get());
  return 1;
}

void SelfVsSupervised(benchmark::State& state, const std::string& file) {
  const bench::ExperimentConfig self = Config(file, "self"), supervised = Config(file, "supervised");
  micro::PairedRatio(
      state, [&] { return Learn(self); }, [&] { return Learn(supervised); });
}

}  // namespace
}  // namespace mmrl

int main(int argc, char** argv) {
  std::vector<mmrl::micro::Target> targets;
  for (const auto& [file, id] :
       std::vector<std::pair<std::string, std::string>>{{"paper.yaml", "Paper"}, {"synthetic.yaml", "Synthetic"}}) {
    const std::string name = "BM_Ratio_SelfAssignmentLearning_" + id;
    benchmark::RegisterBenchmark(name.c_str(), [file](benchmark::State& s) { mmrl::SelfVsSupervised(s, file); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(4);
    targets.push_back({name, "supervised / self learning stage, " + file, 0.5});
  }
  return mmrl::micro::RunWithTargets(argc, argv, targets);
}
