// Rank 0's cost per stored unit: the group commit MPI rank 0 uses (up to 64 units in one
// transaction, each unit a savepoint: app/cluster.h's kGroupCommit) against the writer it
// replaced, a transaction (and so an fsync of the write-ahead log) per write, as one process
// still writes. A unit is what LocalRecords::SaveAgent writes: its agent row, then its trials (the
// sweep's typical 30), each in its own transaction unless batched. Both write into a fresh store
// on the same disk (the system's temporary folder), alternately in the same run.
// Target: >= 5x the units per second.
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench/micro/ratio_main.h"
#include "bench/store/result_store.h"

namespace {

using namespace mmrl;
namespace fs = std::filesystem;

constexpr int kTrials = 30;
constexpr int kBatch = 64;  // as app/cluster.h's kGroupCommit

records::AgentRecord Unit() {
  records::AgentRecord a;
  a.name = "multi-module";
  for (int i = 0; i < kTrials; ++i) {
    a.trials.push_back({static_cast<std::uint64_t>(1000 + i), i % 3 ? "caught" : "timeout", i % 3 != 0, 120 + i, false,
                        0.1 * i, 1.5 + 0.01 * i});
  }
  return a;
}

// A fresh store in the temporary folder, removed when done.
struct Scratch {
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / ("mmrl_writer_bench_" + std::to_string(getpid()) + "_" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    store = std::make_unique<bench::ResultStore>(
        bench::ResultStore::Open((dir / "results.db").string(), {"writer", "", "x: 1\n", 1, "", "r", 1}));
    store->WritePoint({0, "0", {}});
  }
  ~Scratch() {
    store.reset();
    fs::remove_all(dir);
  }
  // Writes `n` units as SaveAgent does (agent row, then trials), from learning seed `next`.
  void Write(int n, bool grouped) {
    static const records::AgentRecord unit = Unit();
    records::AgentRecord row = unit;
    row.trials.clear();
    for (int i = 0; i < n; ++i, ++next) {
      if (grouped && i % kBatch == 0) {
        store->CommitBatch();
        store->BeginBatch();
      }
      store->WriteAgent(0, next, 0, row);
      store->WriteDiagnostics(0, next, unit.name, *unit.diagnostics);
      store->WriteTrials(0, next, unit.name, 0, unit.trials);
    }
    store->CommitBatch();
  }
  fs::path dir;
  std::unique_ptr<bench::ResultStore> store;
  int next = 0;
};

void BM_GroupCommitVsACommitPerWrite(benchmark::State& state) {
  Scratch grouped("grouped"), each("each");
  constexpr int kUnits = 128;
  micro::PairedRatio(
      state,
      [&] {
        grouped.Write(kUnits, true);
        return long{kUnits};
      },
      [&] {
        each.Write(kUnits, false);
        return long{kUnits};
      });
}
BENCHMARK(BM_GroupCommitVsACommitPerWrite)->Unit(benchmark::kMillisecond)->Iterations(6);

}  // namespace

int main(int argc, char** argv) {
  return micro::RunWithTargets(
      argc, argv, {{"BM_GroupCommitVsACommitPerWrite", "rank 0's units/s, group commit / a commit each", 5.0}});
}
