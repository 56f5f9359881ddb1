// Every mmrl subcommand, one row each (app/command.h): its request, the function that declares
// its options and the one that runs it. The order is `mmrl --help`'s.
#include <fmt/format.h>

#include "app/command.h"
#include "app/config_commands.h"
#include "app/identifiability_command.h"
#include "app/ladder_command.h"
#include "app/plan_command.h"
#include "app/power_command.h"
#include "app/run_command.h"
#include "app/scaling_command.h"
#include "app/schema_command.h"
#include "app/store_commands.h"
#include "app/sweep_command.h"

namespace mmrl::app {

std::vector<std::unique_ptr<Command>> Commands() {
  std::vector<std::unique_ptr<Command>> c;
  c.push_back(std::make_unique<CommandOf<CheckRequest>>(AddCheckCommand, CheckCommand));
  c.push_back(std::make_unique<CommandOf<KeysRequest>>(AddKeysCommand, KeysCommand));
  c.push_back(std::make_unique<CommandOf<SchemaRequest>>(AddSchemaCommand, SchemaCommand));
  c.push_back(std::make_unique<CommandOf<TrialsRequest>>(AddTrialsCommand, TrialsCommand));
  c.push_back(std::make_unique<CommandOf<RunRequest>>(AddRunCommand, RunCommand, /*every_rank=*/true));
  c.push_back(std::make_unique<CommandOf<SweepRequest>>(
      AddSweepCommand, [](const SweepRequest& r, Cluster* cluster) { return SweepCommand(r, cluster); },
      /*every_rank=*/true));
  c.push_back(std::make_unique<CommandOf<MergeRequest>>(AddMergeCommand, [](const MergeRequest& r, Cluster*) {
    return MergeCommand(r.shards, r.db, r.out, r.force, r.no_figures);
  }));
  c.push_back(std::make_unique<CommandOf<ReportRequest>>(AddReportCommand, [](const ReportRequest& r, Cluster*) {
    return ReportCommand(r.db, r.out, r.run, r.force, r.no_figures);
  }));
  c.push_back(std::make_unique<CommandOf<ExportRequest>>(AddExportCommand, [](const ExportRequest& r, Cluster*) {
    return ExportCommand(r.db, r.csv, r.run, r.allow_unfinished, r.force);
  }));
  c.push_back(
      std::make_unique<CommandOf<PlanRequest>>(AddPlanCommand, [](const PlanRequest& r, Cluster*) { return Plan(r); }));
  c.push_back(
      std::make_unique<CommandOf<ExportMdpRequest>>(AddExportMdpCommand, [](const ExportMdpRequest& r, Cluster*) {
        return ExportMdp(r.config, r.overrides, r.module, r.out, r.with_joint, r.threads);
      }));
  c.push_back(std::make_unique<CommandOf<PowerRequest>>(AddPowerCommand, [](const PowerRequest& r, Cluster*) {
    fmt::print("{}", PowerReport(r));
    return 0;
  }));
  c.push_back(std::make_unique<CommandOf<ScalingRequest>>(
      AddScalingCommand, [](const ScalingRequest& r, Cluster*) { return ScalingCommand(r); }));
  c.push_back(std::make_unique<CommandOf<IdentifiabilityRequest>>(
      AddIdentifiabilityCommand, [](const IdentifiabilityRequest& r, Cluster*) { return IdentifiabilityCommand(r); }));
  c.push_back(std::make_unique<CommandOf<LadderRequest>>(
      AddLadderCommand, [](const LadderRequest& r, Cluster*) { return LadderCommand(r); }));
  return c;
}

}  // namespace mmrl::app
