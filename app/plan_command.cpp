#include "app/plan_command.h"

#include <CLI/CLI.hpp>

#include "app/cli_checks.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <string>
#include <type_traits>

#include <fmt/format.h>

#include "bench/config/config_error.h"
#include "bench/experiment/experiment_config.h"
#include "bench/experiment/learning.h"
#include "bench/experiment/planner_forms.h"
#include "bench/planner/mdp_files.h"
#include "bench/runner/progress.h"
#include "bench/runner/tbb_executor.h"
#include "bench/runner/threads.h"
#include "common/registry.h"
#include "solver/cholmod_mdp.h"
#include "solver/policy_iteration.h"
#include "solver/value_iteration.h"

namespace mmrl::app {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Peak resident memory of this process (VmHWM). Not getrusage's ru_maxrss: Linux carries that
// over from the parent's image across fork + exec, so a benchmark driver's size would leak in.
double PeakRssMiB() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  }
  return 0.0;
}

template <class Model>
solver::ValueIterationResult Solve(const Model& m, const PlanRequest& r) {
  const solver::ValueIterationConfig config{r.discount, r.tolerance, r.max_iterations};
  if constexpr (!std::is_same_v<Model, solver::CholmodMdp>) {
    if (bench::PlanMethodNamed(r.method).kind == bench::MethodKind::kPolicyIteration) {
      return solver::PolicyIteration(m, config);
    }
  }
  solver::ValueIterationResult out;
  bench::WithThreads(r.threads, [&] { out = solver::ValueIteration(m, config, bench::TbbExecutor()); });
  return out;
}

struct Solved {
  solver::ValueIterationResult result;
  int states = 0, actions = 0;
  long nonzeros = 0;
  double load_ms = 0, solve_ms = 0, model_mib = 0;
  double flops_per_sweep = 0;  // factored form only (its kernel's arithmetic); 0 otherwise
};

template <class Model>
Solved Run(const Model& model, const PlanRequest& r, double load_ms, double model_bytes) {
  Solved s;
  s.load_ms = load_ms;
  s.states = model.States();
  s.actions = model.Actions();
  s.nonzeros = model.NonZeros();
  s.model_mib = model_bytes / (1024.0 * 1024.0);
  const auto t = Clock::now();
  s.result = Solve(model, r);
  s.solve_ms = MsSince(t);
  return s;
}

}  // namespace

int Plan(const PlanRequest& r) {
  const bench::PlanMethod* method = bench::FindPlanMethod(r.method);
  if (method == nullptr) {
    throw bench::ConfigError("--method: expected " + bench::KnownPlanMethods() + ", got '" + r.method + "'");
  }
  const bench::ModelForm* form = bench::FindModelForm(r.form);
  if (form == nullptr) {
    throw bench::ConfigError("--form: expected " + RowNames(bench::ModelForms()) + ", got '" + r.form + "'");
  }
  if (form->sweep_only && method->kind != bench::MethodKind::kValueIteration) {
    throw bench::ConfigError("--form " + r.form + ": only with --method value-iteration (it is a sweep kernel)");
  }
  if (!(r.discount >= 0 && r.discount < 1))
    throw bench::ConfigError(fmt::format("--gamma: expected a number in [0, 1), got {}", r.discount));
  if (!(r.tolerance > 0))
    throw bench::ConfigError(fmt::format("--tolerance: expected a number > 0, got {}", r.tolerance));
  const auto t = Clock::now();
  Solved s;
  if (form->kind == bench::FormKind::kExplicitCholmod) {
    const solver::SparseMdp m = bench::ReadExplicitMdp(r.mdp_dir);
    const solver::CholmodMdp c(m);
    s = Run(c, r, MsSince(t), static_cast<double>(m.NonZeros()) * 12.0 + static_cast<double>(m.R.size()) * 8.0);
  } else if (form->kind == bench::FormKind::kExplicit) {
    const solver::SparseMdp m = bench::ReadExplicitMdp(r.mdp_dir);
    s = Run(m, r, MsSince(t), static_cast<double>(m.NonZeros()) * 12.0 + static_cast<double>(m.R.size()) * 8.0);
  } else {
    solver::FactoredMdp m = bench::ReadFactoredMdp(r.mdp_dir);
    m.Densify();  // as the engine plans its learned modules: mostly full factors take the dense products
    double dense_bytes = 0;
    for (const auto* copies : {&m.Pb_dense, &m.PoT_dense, &m.Pc_dense}) {
      for (const auto& f : *copies) dense_bytes += static_cast<double>(f.size()) * 8.0;
    }
    s = Run(m, r, MsSince(t),
            static_cast<double>(m.NonZeros()) * 12.0 + static_cast<double>(m.R.size()) * 8.0 + dense_bytes);
    s.flops_per_sweep = m.FlopsPerSweep();
  }
  const auto& v = s.result;
  const double per_sweep = v.sweeps > 0 ? s.solve_ms / v.sweeps : 0.0;
  if (!r.save_v.empty()) {
    std::ofstream out(r.save_v, std::ios::binary);
    out.write(reinterpret_cast<const char*>(v.V.data()), static_cast<std::streamsize>(v.V.size() * sizeof(double)));
    if (!out) throw std::runtime_error(r.save_v + ": cannot write V");
  }
  if (r.json) {
    fmt::print(
        "{{\"mdp\": \"{}\", \"states\": {}, \"actions\": {}, \"form\": \"{}\", \"method\": \"{}\", \"threads\": {}, "
        "\"gamma\": {}, \"tolerance\": {}, \"nonzeros\": {}, \"iterations\": {}, \"sweeps\": {}, \"converged\": {}, "
        "\"ms_per_sweep\": {:.6g}, \"solve_ms\": {:.6g}, \"load_ms\": {:.6g}, \"residual\": {:.6g}, "
        "\"error_bound\": {:.6g}, \"model_mib\": {:.6g}, \"peak_rss_mib\": {:.6g}, \"flops_per_sweep\": {:.6g}}}\n",
        r.mdp_dir, s.states, s.actions, r.form, r.method,
        method->kind == bench::MethodKind::kPolicyIteration || form->sweep_only ? 1
                                                                                : bench::EffectiveThreads(r.threads),
        r.discount, r.tolerance, s.nonzeros, v.iterations, v.sweeps, v.converged ? "true" : "false", per_sweep,
        s.solve_ms, s.load_ms, v.residual, v.error_bound, s.model_mib, PeakRssMiB(), s.flops_per_sweep);
  } else {
    fmt::print("{}: {} states, {} actions, {} stored entries ({} form, {:.1f} MiB), loaded in {:.0f} ms\n", r.mdp_dir,
               s.states, s.actions, s.nonzeros, r.form, s.model_mib, s.load_ms);
    fmt::print(
        "{}: {} iterations, {} sweeps, {:.3f} ms per sweep, {:.1f} ms in all; {}; residual {:.3g}, so "
        "max |V - V*| <= {:.3g}; peak RSS {:.0f} MiB\n",
        r.method, v.iterations, v.sweeps, per_sweep, s.solve_ms, v.converged ? "converged" : "NOT converged",
        v.residual, v.error_bound, PeakRssMiB());
  }
  return v.converged ? 0 : 3;
}

int ExportMdp(const std::string& path, const std::vector<std::string>& overrides, const std::string& module,
              const std::string& out, bool with_joint, int threads) {
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(path, overrides);
  const auto names = bench::ModuleAssignment(config).Names();
  if (module != "pooled" && std::find(names.begin(), names.end(), module) == names.end()) {
    std::string known = "pooled";
    for (const auto& n : names) known += ", " + n;
    throw bench::ConfigError(fmt::format("--module: unknown module '{}', expected one of {}", module, known));
  }
  if (config.spec.camera.heading_sectors > 1) {  // refused before exploring, not after
    throw bench::ConfigError(
        fmt::format("camera.heading_sectors: export-mdp writes the two-factor benchmark format (gen_mdp.py); a model "
                    "with a heading "
                    "factor of {} sectors has three factors",
                    config.spec.camera.heading_sectors));
  }
  if (config.decisions.at_state_changes) {
    throw bench::ConfigError(
        "decisions.at_state_changes: export-mdp writes a per-step MDP (gen_mdp.py's format); decisions "
        "at state changes plan a semi-MDP of holds, which that format cannot hold");
  }
  bench::CheckMdpOutput(out);  // before exploring, not after
  const core::Experience experience = bench::Explore(config, threads, bench::StderrIsTerminal());
  const solver::FactoredMdp mdp = bench::ModuleModel(experience, config, module);
  bench::WriteMdp(mdp, out, with_joint);
  fmt::print("{}: module '{}' of {} ({} states, {} actions) written; solve it with mmrl plan --mdp {} --gamma {}\n",
             out, module, path, mdp.States(), mdp.Actions(), out, config.planner.vi.discount);
  return 0;
}

CLI::App* AddPlanCommand(CLI::App& app, PlanRequest& request) {
  auto* plan = app.add_subcommand("plan",
                                  "Solve an MDP folder in the benchmark format (gen_mdp.py, mmrl export-mdp) and\n"
                                  "print sweeps, time per sweep, time to converge, the error bound and peak memory");
  plan->add_option("--mdp", request.mdp_dir, "folder with Pb_<a>.mtx, Po_<a>.mtx, [P_<a>.mtx,] R.mtx, terminal.txt")
      ->required();
  std::string methods, forms;  // the registered ones (bench/experiment/planner_forms.cpp)
  for (const auto& m : bench::PlanMethods())
    methods += fmt::format("{}{}: {}", methods.empty() ? "" : "\n", m.name, m.doc);
  for (const auto& f : bench::ModelForms()) forms += fmt::format("{}{}: {}", forms.empty() ? "" : "\n", f.name, f.doc);
  plan->add_option("--method", request.method, methods)->capture_default_str();
  plan->add_option("--form", request.form, forms)->capture_default_str();
  plan->add_option("--gamma", request.discount, "discount")->capture_default_str();
  plan->add_option("--tolerance", request.tolerance, "stop when the Bellman residual is below this")
      ->capture_default_str();
  plan->add_option("--max-iterations", request.max_iterations, "sweep (or improvement) cap")
      ->capture_default_str()
      ->check(PositiveNumber());
  plan->add_option("--threads,-j", request.threads, "workers for a sweep's blocks (0 = all cores)")
      ->capture_default_str()
      ->check(ThreadCount());
  plan->add_flag("--json", request.json, "one JSON object; keys name their units (ms_per_sweep, peak_rss_mib)");
  plan->add_option("--save-v", request.save_v, "write V as raw float64 in state order s = b * no + o");
  return plan;
}

CLI::App* AddExportMdpCommand(CLI::App& app, ExportMdpRequest& request) {
  auto* export_mdp = app.add_subcommand("export-mdp",
                                        "Explore and fit a config, then write one module's model in the\n"
                                        "benchmark MDP format (so other solvers can run on it)");
  export_mdp->add_option("config", request.config, "YAML config file")->required();
  export_mdp->add_option("overrides", request.overrides, "dotted key=value overrides");
  export_mdp->add_option("--module", request.module, "module name (a behaviour, e.g. stop) or pooled")
      ->capture_default_str();
  export_mdp->add_option("--out,-o", request.out, "output folder")->required();
  export_mdp->add_flag("--joint", request.with_joint,
                       "also write the explicit joint matrices P_<a>.mtx (K^4 entries each)");
  export_mdp->add_option("--threads,-j", request.threads, "worker threads (0 = all cores)")->check(ThreadCount());
  return export_mdp;
}

}  // namespace mmrl::app
