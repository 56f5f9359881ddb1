// mmrl: the command-line tool. Every subcommand is a row of app/commands.cpp (`mmrl --help` lists
// them): check, keys, trials, run, sweep, merge, report, export, plan, export-mdp, power, scaling,
// identifiability. main starts MPI when launched by mpirun, declares the commands, parses, and
// runs the one asked for; every bad input exits 2, every other failure 1.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "app/cluster.h"
#include "app/command.h"
#include "bench/config/config_error.h"
#include "bench/experiment/provenance.h"
#include "bench/planner/mdp_files.h"
#include "bench/store/result_store.h"
#include "reports/output_folder.h"
#ifdef MMRL_WITH_MPI
#include "app/mpi/mpi_cluster.h"
#endif

namespace {

using namespace mmrl;

// Bad input (a file, a store, a folder) exits 2, anything else 1.
bool IsInputError(const std::exception& e) {
  return dynamic_cast<const bench::StoreError*>(&e) || dynamic_cast<const bench::MdpFileError*>(&e) ||
         dynamic_cast<const bench::ConfigError*>(&e) || dynamic_cast<const reports::OutputFolderError*>(&e);
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun every rank runs this program: MPI starts before the command line is read.
  std::unique_ptr<app::Cluster> cluster;
#ifdef MMRL_WITH_MPI
  if (app::LaunchedByMpirun()) cluster = app::MakeMpiCluster(&argc, &argv);
#endif
  const int rank = cluster ? cluster->Rank() : 0;
  CLI::App cli{
      "mmrl: multi-module model-based RL (Takahashi, Edazawa & Asada) on a Box2D soccer field,\n"
      "evaluated in parallel batches. Configs are YAML; any setting can be overridden as key=value\n"
      "(see `mmrl keys`). Same config and seed give the same results at any thread count."};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", fmt::format("mmrl {} (revision {})", bench::Version(), bench::BuildRevision()),
                       "Print the version and the source revision this binary was built from (as summary.json "
                       "records it), and exit");
  const std::vector<std::unique_ptr<app::Command>> commands = app::Commands();
  std::vector<CLI::App*> parsed_by;
  for (const auto& command : commands) parsed_by.push_back(command->Add(cli));

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // One message, from rank 0; every bad command line exits 2, as every other bad input does, and
    // the values it echoes are shown with their control characters escaped.
    if (e.get_exit_code() == 0) return rank == 0 ? cli.exit(e) : 0;  // --help, --version
    if (rank == 0) {
      std::fprintf(stderr, "%s\nRun with --help for more information.\n", bench::Printable(e.what()).c_str());
    }
    return 2;
  }
  try {
    for (std::size_t i = 0; i < commands.size(); ++i) {
      if (!*parsed_by[i]) continue;
      // One rank has no one to serve: it runs as a plain process (the same results, no server thread).
      app::Cluster* ranks = cluster && cluster->Size() > 1 ? cluster.get() : nullptr;
      if (rank != 0 && !commands[i]->OnEveryRank()) return 0;  // the other commands run on rank 0 alone
      return commands[i]->Run(ranks);
    }
  } catch (const std::exception& e) {
    const bool input = IsInputError(e);
    std::fprintf(stderr, "error: %s\n", bench::Printable(e.what()).c_str());  // input echoed never drives the terminal
    // On MPI ranks the others may be waiting for this one: end the job rather than leave them.
    if (cluster && cluster->Size() > 1) cluster->Abort(input ? 2 : 1);
    return input ? 2 : 1;
  }
  return 0;
}
