#include "app/identifiability_command.h"

#include "app/cli_checks.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "bench/config/config_error.h"
#include "bench/experiment/ceiling.h"
#include "bench/experiment/context_factor.h"
#include "bench/experiment/resources.h"
#include "bench/runner/progress.h"
#include "bench/runner/threads.h"
#include "reports/report_parts.h"

namespace mmrl::app {
namespace {

using core::Estimate;

// Ages at which the filter's accuracy is printed: the first steps, then every tenth of the period.
std::vector<std::size_t> PrintedAges(std::size_t n) {
  std::vector<std::size_t> ages;
  for (std::size_t k : {0, 1, 2, 5, 10, 20, 30, 45, 60, 90, 120, 180, 240, 300}) {
    if (k < n) ages.push_back(k);
  }
  if (n > 0 && ages.back() != n - 1) ages.push_back(n - 1);
  return ages;
}

// A JSON number, or null for NaN and infinities (which JSON does not have).
std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("null"); }

// The filter's information at the last age of the period that has steps (nats), or NaN.
const Estimate* InformationAtPeriodEnd(const core::Identifiability& r) {
  for (std::size_t k = r.information_by_age.size(); k-- > 0;) {
    if (r.information_by_age[k].steps > 0) return &r.information_by_age[k];
  }
  return nullptr;
}

std::string Json(const Estimate& e) {
  const auto num = Num;
  return fmt::format(
      "{{\"mean\": {}, \"raw\": {}, \"check\": {}, \"se\": {}, \"se_test\": {}, \"se_fit\": {}, \"steps\": {}, "
      "\"episodes\": {}, \"settled\": {}}}",
      num(e.mean), num(e.raw), num(e.check), num(e.se), num(e.se_test), num(e.se_fit), e.steps, e.episodes,
      core::Settled(e) ? "true" : "false");
}

}  // namespace

std::string CeilingJson(const core::Identifiability& r, const bench::Ceiling& c) {
  std::string kl;
  for (std::size_t i = 0; i < r.kl.size(); ++i) {
    std::string row;
    for (const auto& e : r.kl[i]) row += (row.empty() ? "" : ", ") + Json(e);
    kl += fmt::format("{}[{}]", kl.empty() ? "" : ", ", row);
  }
  std::string ages;
  for (const auto& e : r.accuracy_by_age) ages += (ages.empty() ? "" : ", ") + Json(e);
  std::string info;
  for (const auto& e : r.information_by_age) info += (info.empty() ? "" : ", ") + Json(e);
  std::string change, pinned;
  for (double v : r.change_rate) change += (change.empty() ? "" : ", ") + Num(v);
  for (double v : r.pinned_share) pinned += (pinned.empty() ? "" : ", ") + Num(v);
  const double per_second = r.mutual_information.mean / (r.frames_per_step * c.control_period);
  const Estimate* end = InformationAtPeriodEnd(r);
  return fmt::format(
      "{{\"fit_steps\": {}, \"fit_groups\": {}, \"test_steps\": {}, \"test_episodes\": {}, \"kl_nats_per_step\": [{}], "
      "\"control_steps_per_step\": {}, \"mutual_information_nats_per_step\": {}, "
      "\"mutual_information_nats_per_second\": {}, "
      "\"filter_accuracy_within_period\": {}, \"filter_accuracy_by_steps_since_redraw\": [{}], "
      "\"information_nats_by_steps_since_redraw\": [{}], \"information_nats_at_period_end\": {}, "
      "\"cell_change_rate_per_step\": [{}], \"pinned_share\": [{}], \"filter_accuracy_within_period_unpinned\": {}, "
      "\"settled\": {}}}",
      r.fit_steps, r.fit_groups, r.test_steps, r.test_episodes, kl, Num(r.frames_per_step), Json(r.mutual_information),
      Num(per_second), Json(r.accuracy), ages, info, end ? Json(*end) : std::string("null"), change, pinned,
      Json(r.accuracy_unpinned), core::Settled(r) ? "true" : "false");
}

namespace {

// The context factors, "heading x ...".
std::string ContextText(const bench::Ceiling& c) {
  std::string out;
  for (const auto& n : c.context) out += (out.empty() ? "" : " x ") + n;
  return out;
}

// What was measured: the run, the observation design, the exploration policy, the period.
void PrintDesign(const bench::ExperimentConfig& config, const IdentifiabilityRequest& request, const bench::Ceiling& c,
                 int threads) {
  const core::Identifiability& r = c.ceiling;
  const core::CellLayout cells = config.spec.camera.Layout();
  fmt::print(
      "identifiability of {} (seed {}): {} fit episodes ({:.2f} M steps), {} test episodes ({:.2f} M steps), "
      "{:.1f} s on {} threads ({:.1f} s of it estimating, the rest simulating)\n",
      request.config, config.seed, c.fit_episodes, static_cast<double>(r.fit_steps) / 1e6, c.test_episodes,
      static_cast<double>(r.test_steps) / 1e6, c.seconds, threads, c.estimate_seconds);
  fmt::print(
      "observation: the opponent's cell ({} sectors x {} rings + not seen + terminal = {} cells){}, {} actions; "
      "exploration policy (random actions {}, episodes of at most {} steps{})\n",
      cells.sectors, cells.rings, cells.Count(),
      c.context.empty() ? std::string()
                        : fmt::format(" x the context ({}: {} values)", ContextText(c), c.context_levels),
      config.spec.Actions().Size(),
      c.decide_at_changes > 0
          ? fmt::format(
                "held until the observed state changes or {} steps pass: one transition per decision, its "
                "outcome the next cell and its length (bins 1, 2-3, 4-7, ...); {:.2f} control steps per decision",
                c.decide_at_changes, r.frames_per_step)
          : fmt::format("held {} step{}", config.explore.hold_steps, config.explore.hold_steps == 1 ? "" : "s"),
      config.explore.max_steps, config.explore.spawn_anywhere ? ", bodies spawned anywhere" : "");
  fmt::print("behaviour period: {} steps ({:.3g} s at {:.0f} ms per step); behaviours redrawn uniformly\n\n",
             c.period_steps, c.period_steps * c.control_period, 1000 * c.control_period);
}

// The behaviours' laws: per-step KL, mutual information, the filter's accuracy, and whether it settled.
void PrintLaws(const bench::ExperimentConfig& config, const bench::Ceiling& c) {
  const core::Identifiability& r = c.ceiling;
  const auto& names = c.behaviours;
  fmt::print("per-step KL(row || column), nats (standard error), on {} test episodes:\n{:<10}", r.test_episodes, "");
  for (const auto& n : names) fmt::print("{:>24}", n);
  fmt::print("\n");
  for (std::size_t i = 0; i < names.size(); ++i) {
    fmt::print("{:<10}", names[i]);
    for (std::size_t j = 0; j < names.size(); ++j) {
      const Estimate& e = r.kl[i][j];
      fmt::print("{:>24}", i == j ? std::string("-") : fmt::format("{:.5f} ({:.5f})", e.mean, e.se));
    }
    fmt::print("   ({} steps)\n", r.kl[i][i].steps);
  }
  const Estimate& mi = r.mutual_information;
  const double per_second = mi.mean / (r.frames_per_step * c.control_period);
  fmt::print(
      "\nmutual information I(behaviour; next cell | cell, action), against the behaviours' shares in each cell: "
      "{:.5f} nats per step (SE {:.5f}) = {:.4f} nats per second\n",
      mi.mean, mi.se, per_second);
  fmt::print(
      "filter on these laws (knows the redraw times; the Bayes filter if the cells were Markov; chance {:.3f}): "
      "accuracy {:.3f} (SE {:.3f}) over {} control steps within a period\n  after k steps since a redraw:",
      1.0 / static_cast<double>(names.size()), r.accuracy.mean, r.accuracy.se, r.accuracy.steps);
  for (std::size_t k : PrintedAges(r.accuracy_by_age.size())) {
    if (r.accuracy_by_age[k].steps > 0) fmt::print("  {}: {:.3f}", k, r.accuracy_by_age[k].mean);
  }
  if (const Estimate* end = InformationAtPeriodEnd(r)) {
    fmt::print(
        "\n  information it holds about the behaviour by the period's end: {:.4f} nats (SE {:.4f}) of log {} = {:.3f}",
        end->mean, end->se, names.size(), std::log(static_cast<double>(names.size())));
  }
  fmt::print("\n  opponent cell changes per step:");
  for (std::size_t i = 0; i < names.size(); ++i) fmt::print("  {} {:.3f}", names[i], r.change_rate[i]);
  fmt::print("\n  steps with the opponent pinned (driven, moving < 2 mm):");
  for (std::size_t i = 0; i < names.size(); ++i) fmt::print("  {} {:.3f}", names[i], r.pinned_share[i]);
  fmt::print("\n  accuracy on the steps it is not pinned: {:.3f} (SE {:.3f}) over {} control steps",
             r.accuracy_unpinned.mean, r.accuracy_unpinned.se, r.accuracy_unpinned.steps);
  if (!core::Settled(r)) {
    std::string which;
    for (std::size_t i = 0; i < names.size(); ++i) {
      for (std::size_t j = 0; j < names.size(); ++j) {
        if (i != j && !core::Settled(r.kl[i][j])) which += fmt::format(" KL({}||{})", names[i], names[j]);
      }
    }
    if (!core::Settled(r.mutual_information)) which += " the mutual information";
    if (!core::Settled(r.accuracy)) which += " the accuracy";
    fmt::print("\nNOT SETTLED:{}.", which.empty() ? " too few fit groups" : which);
    fmt::print(
        " For these the extrapolations to infinite fit data from the 1/G groups and from the halves differ by "
        "more than two standard errors: their bias does not shrink as 1/N yet, the laws are too sparse for this "
        "design ({:.0f} fit steps per context and action), and they are guesses. Raise --fit-episodes.\n",
        static_cast<double>(r.fit_steps) /
            (static_cast<double>(r.kl.size()) * static_cast<double>(config.spec.Actions().Size()) *
             static_cast<double>(config.spec.camera.Layout().Count() * c.context_levels)));
  }
}

// How the fit's bias was removed: the KL from 1/G of the fit, from all of it, and extrapolated.
void PrintBias(const bench::Ceiling& c) {
  const core::Identifiability& r = c.ceiling;
  const auto& names = c.behaviours;
  const double G = r.fit_groups;
  fmt::print(
      "\nstandard errors combine the test episodes' spread and the fit's (the spread over {} disjoint groups of fit "
      "episodes).\nA held-out KL from estimated laws is biased by a term shrinking as 1/(fit steps); the figures "
      "above are extrapolated to infinite fit data.\nKL(row || column) with laws fitted on 1/{} of the fit "
      "episodes -> on all of them -> extrapolated:\n",
      r.fit_groups, r.fit_groups);
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (i == j) continue;
      const Estimate& e = r.kl[i][j];
      const double groups_mean = G > 1 ? G * e.raw - (G - 1) * e.mean : e.raw;
      fmt::print("  {:>6} || {:<6} {:.5f} -> {:.5f} -> {:.5f}\n", names[i], names[j], groups_mean, e.raw, e.mean);
    }
  }
}

// Learning seed 0's models on the same test episodes and under the learned policy, against the ceiling.
void PrintLearned(const bench::ExperimentConfig& config, const bench::Ceiling& c) {
  const core::Identifiability& r = c.ceiling;
  const auto& names = c.behaviours;
  const core::Identifiability& l = c.learned_on_test;
  const auto verdict = [](const Estimate& learned, const Estimate& ceiling) {
    // conservative: the two share the test steps, so their difference varies less than this
    return learned.mean <= ceiling.mean + 2 * std::hypot(ceiling.se, learned.se)
               ? "at or below it (within 2 standard errors)"
               : "ABOVE the ceiling's filter: something beyond these laws helps (the behaviours' shares of the "
                 "steps, "
                 "or laws fitted under this policy: the cells are not Markov)";
  };
  fmt::print(
      "\nlearning seed 0 ({} episodes, model.prior {}), its models on the same test episodes:\n"
      "  filter accuracy within a period {:.3f} (SE {:.3f}) against the ceiling's {:.3f} (SE {:.3f}): {}\n",
      c.learned_episodes, config.model.prior, l.accuracy.mean, l.accuracy.se, r.accuracy.mean, r.accuracy.se,
      verdict(l.accuracy, r.accuracy));
  const auto& shares = c.ceiling_on_policy.behaviour_share;
  const double majority = shares.empty() ? 0.0 : *std::max_element(shares.begin(), shares.end());
  fmt::print(
      "  under the learned policy (its multi-module agent's first {} evaluation trials, every step): the gate "
      "identifies {:.3f} (SE {:.3f}), a filter on the learned laws {:.3f} (SE {:.3f}), on the ceiling's laws "
      "{:.3f} (SE {:.3f}); the gate is {}.\n  There the most common behaviour holds {:.3f} of the steps (trials "
      "end sooner under some behaviours): a gate leaning towards it scores that much without identifying "
      "anything, and the filters, which start each draw from a uniform prior, do not use it.\n",
      c.policy_trials, c.gate_on_policy.mean, c.gate_on_policy.se, c.learned_on_policy.accuracy.mean,
      c.learned_on_policy.accuracy.se, c.ceiling_on_policy.accuracy.mean, c.ceiling_on_policy.accuracy.se,
      verdict(c.gate_on_policy, c.ceiling_on_policy.accuracy), majority);
  fmt::print(
      "  KL(row || column) of its models, the gap of its own held-out cross log-loss (as the run report gives "
      "it), the ceiling's.\n  Noise in the laws inflates a KL between them, so a learned KL may exceed the "
      "ceiling's: it bounds accuracy, not KL.\n");
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (i == j) continue;
      const std::string gap =
          c.learned_heldout_gap.empty() ? std::string("-") : fmt::format("{:.5f}", c.learned_heldout_gap[i][j]);
      fmt::print("  {:>6} || {:<6} learned {:.5f} (SE {:.5f}), held-out gap {}, ceiling {:.5f} (SE {:.5f})\n", names[i],
                 names[j], l.kl[i][j].mean, l.kl[i][j].se, gap, r.kl[i][j].mean, r.kl[i][j].se);
    }
  }
}

void PrintText(const bench::ExperimentConfig& config, const IdentifiabilityRequest& request, const bench::Ceiling& c,
               int threads) {
  PrintDesign(config, request, c, threads);
  PrintLaws(config, c);
  PrintBias(c);
  if (c.learned) PrintLearned(config, c);
}

}  // namespace

CLI::App* AddIdentifiabilityCommand(CLI::App& app, IdentifiabilityRequest& request) {
  auto* cmd = app.add_subcommand(
      "identifiability",
      "The identifiability ceiling of a config's observation design, from the simulator: how much the\n"
      "observed opponent transition (cell, action -> next cell) says about the opponent's behaviour.\n"
      "Simulates many exploration episodes (the same cells, actions and random policy as learning, a seed\n"
      "stream of its own), fits each behaviour's true law on the fit episodes and scores disjoint test\n"
      "episodes: per-step KL between behaviours, mutual information per step and per second, and the\n"
      "accuracy of the Bayes-optimal filter (knows the laws and the redraw times) by steps since a redraw.\n"
      "Standard errors treat episodes as independent. Learning seed 0's own models are scored beside it.");
  cmd->add_option("config", request.config, "YAML config file")->required();
  cmd->add_option("overrides", request.overrides, "dotted key=value overrides, e.g. camera.sectors=16");
  cmd->add_option("--fit-episodes", request.fit_episodes,
                  "episodes the true laws are fitted on (default 10 x explore.episodes)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--test-episodes", request.test_episodes,
                  "disjoint episodes every figure is computed on (default 2 x explore.episodes)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--policy-trials", request.policy_trials,
                  "evaluation trials of learning seed 0's multi-module agent the ceiling is also scored on (default "
                  "eval.trials)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option(
         "--heading-sectors", request.heading_sectors,
         "heading in the state: the far goal centre's bearing sector (of this many) joins the opponent's cell\n"
         "as the context, P(o' | o, h, a) (0: the config's camera.heading_sectors, none when it is 1)")
      ->check(CLI::Range(0, 64));
  std::string factors;
  for (const auto& [name, doc] : bench::RegisteredContextFactors()) factors += fmt::format("\n  {}: {}", name, doc);
  cmd->add_option("--context", request.context,
                  "the laws' context besides the opponent's cell and the action: registered context factors,\n"
                  "comma-separated, in order, or none (default: heading when it is measured, else none)" +
                      factors)
      ->delimiter(',')
      ->check(CLI::Validator(
          [](std::string& name) {
            return name == "none" || bench::FindContextFactor(name) != nullptr
                       ? std::string()
                       : "unknown context factor '" + name + "', expected none or one of " +
                             bench::KnownContextFactorNames();
          },
          "FACTOR"));
  cmd->add_option(
         "--decide-at-changes", request.decide_at_changes,
         "decisions at state changes: each random action is held until the observed state changes or this many\n"
         "control steps pass; a transition is one decision, its outcome the next cell and its length in\n"
         "bins 1, 2-3, 4-7, ... (0: off; default: the config's, decisions.max_hold with decisions.at_state_changes)")
      ->check(CLI::Range(0, 250));
  cmd->add_flag(
      "--no-learned", request.no_learned,
      "skip learning seed 0's models (saves one exploration; always skipped for a design the pipeline lacks)");
  cmd->add_option("--threads,-j", request.threads, "worker threads (0 = all cores)")->check(ThreadCount());
  cmd->add_flag("--json", request.json, "one JSON object on stdout (keys name their units)");
  return cmd;
}

int IdentifiabilityCommand(const IdentifiabilityRequest& request) {
  const bench::ExperimentConfig config = bench::LoadExperimentConfig(request.config, request.overrides);
  bench::CeilingOptions options;
  options.fit_episodes = request.fit_episodes;
  options.test_episodes = request.test_episodes;
  options.learned = !request.no_learned;
  options.heading_sectors = request.heading_sectors;
  options.policy_trials = request.policy_trials;
  options.decide_at_changes = request.decide_at_changes;
  if (!request.context.empty()) {  // "none": the opponent's cell and the action alone
    const bool none = std::find(request.context.begin(), request.context.end(), "none") != request.context.end();
    if (none && request.context.size() > 1)
      throw std::invalid_argument("--context: none stands alone, or list factors");
    options.context.emplace(none ? std::vector<std::string>{} : request.context);
    try {
      bench::ContextList(*options.context, {});  // unknown names are refused by the option; repeats here
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--context: ") + e.what());
    }
  }
  options.threads = request.threads;
  options.progress = bench::StderrIsTerminal();
  const std::uint64_t need = bench::CeilingMemory(config, options);
  const std::uint64_t have = bench::MachineResources().memory_bytes;
  if (have > 0 && static_cast<double>(need) > 0.8 * static_cast<double>(have)) {
    throw bench::ConfigError(
        fmt::format("--test-episodes, --fit-episodes, camera.sectors, camera.ring_edges: the "
                    "ceiling would hold about {:.1f} GB, more than 80% of this machine's {:.1f} GB",
                    static_cast<double>(need) / 1e9, static_cast<double>(have) / 1e9));
  }
  const int threads = bench::EffectiveThreads(request.threads);
  const bench::Ceiling c = bench::MeasureCeiling(config, options);
  if (!request.json) {
    PrintText(config, request, c, threads);
    return 0;
  }
  std::string names;
  for (const auto& n : c.behaviours) names += (names.empty() ? "" : ", ") + reports::JsonString(n);
  std::string context;
  for (const auto& n : c.context) context += (context.empty() ? "" : ", ") + reports::JsonString(n);
  std::string gap;
  for (const auto& row : c.learned_heldout_gap) {
    std::string r;
    for (double v : row) r += (r.empty() ? "" : ", ") + Num(v);
    gap += fmt::format("{}[{}]", gap.empty() ? "" : ", ", r);
  }
  fmt::print(
      "{{\"config\": {}, \"seed\": {}, \"behaviours\": [{}], \"fit_episodes\": {}, \"test_episodes\": {}, "
      "\"period_steps\": {}, \"control_period_s\": {:.6g}, \"heading_sectors\": {}, \"context\": [{}], "
      "\"context_levels\": {}, \"decide_at_changes\": {}, "
      "\"threads\": {}, \"seconds\": {:.3f}, \"estimate_seconds\": {:.3f}, "
      "\"ceiling\": {}, \"learned\": {}, \"learned_heldout_gap_nats_per_step\": [{}], \"policy_trials\": {}, "
      "\"ceiling_on_policy\": {}, \"learned_on_policy\": {}, \"gate_on_policy\": {}}}\n",
      reports::JsonString(request.config), config.seed, names, c.fit_episodes, c.test_episodes, c.period_steps,
      c.control_period, c.heading_sectors, context, c.context_levels, c.decide_at_changes, threads, c.seconds,
      c.estimate_seconds, CeilingJson(c.ceiling, c), c.learned ? CeilingJson(c.learned_on_test, c) : "null", gap,
      c.policy_trials, c.learned ? CeilingJson(c.ceiling_on_policy, c) : "null",
      c.learned ? CeilingJson(c.learned_on_policy, c) : "null", c.learned ? Json(c.gate_on_policy) : "null");
  return 0;
}

}  // namespace mmrl::app
