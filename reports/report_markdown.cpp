// report.md: what a reader checks first (Table 1 over learning seeds, the declared contrasts),
// then the trial-level tests of one learned system, the identification diagnostics, the figures,
// where the time went and every setting.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reports/report_parts.h"

namespace mmrl::reports {
namespace {

std::string Pct(double v) { return fmt::format("{:.1f}%", 100.0 * v); }
std::string Points(double v) { return fmt::format("{:+.1f}", 100.0 * v); }
std::string MarginPoints(double v) { return fmt::format("{:g}", 100.0 * v); }
std::string PValue(double p) {
  if (std::isnan(p)) return "-";
  if (p <= 0.0) return "< 1e-300";  // below double precision
  return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p);
}

std::string PaperCell(const std::optional<PublishedRate>& paper) {
  if (!paper) return "-";
  return fmt::format("{:.0f}% (n = {})",
                     100.0 * static_cast<double>(paper->successes) / static_cast<double>(paper->trials), paper->trials);
}

// The paper's own contrasts, tested on its own counts (typed once, in the agent registry).
std::string PaperNote(const Summary& s) {
  std::string out;
  if (s.seeds.empty()) return out;
  for (const auto& c : s.seeds[0].comparisons) {
    if (!c.paper_fisher_p) continue;
    const AgentAcross *a = nullptr, *b = nullptr;
    for (const auto& x : s.agents) {
      if (x.name == c.a) a = &x;
      if (x.name == c.b) b = &x;
    }
    out += fmt::format("The paper's {} vs {} ({}/{} vs {}/{}) is {} on its own (Fisher's exact p = {:.3f}).\n", c.a,
                       c.b, a->paper->successes, a->paper->trials, b->paper->successes, b->paper->trials,
                       *c.paper_fisher_p < 0.05 ? "significant" : "not significant", *c.paper_fisher_p);
  }
  return out;
}

// A t interval of a rate, clipped to [0, 100%] (with few seeds it can reach past either end).
std::string SeedInterval(const MeanInterval& m) {
  if (!m.HasInterval()) return "- (one seed)";
  const bool clipped = m.ci.lo < 0.0 || m.ci.hi > 1.0;
  return fmt::format("[{:.1f}%, {:.1f}%]{}", 100 * std::max(0.0, m.ci.lo), 100 * std::min(1.0, m.ci.hi),
                     clipped ? " (clipped)" : "");
}

std::string Table1(const Summary& s) {
  const auto& adaptive = s.adaptive_agents;
  std::string md = fmt::format(
      "## Table 1, the paper's and ours\n\nOurs is the mean success rate over {} learning seed(s) (each explores, fits "
      "and "
      "plans anew), {} trials per agent and seed{}, the same trial seeds for every agent within a seed. The interval "
      "is "
      "Student's t across the learning seeds, the unit of inference; the pooled Wilson interval would treat every "
      "trial "
      "as independent evidence and is in summary.json for reference only.\n\n",
      s.learn_seeds, s.trials_per_seed,
      adaptive.empty() ? ""
                       : " (the budget: agents marked (adaptive) stopped earlier on some seeds, so their trials "
                         "column is smaller and their rates are measured where a stopping rule fired)");
  md +=
      "| system | paper | ours | 95% interval across seeds | seed min - max | trials (all seeds) | collided | timeout "
      "| what it is |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& a : s.agents) {
    auto outcome = [&](const char* o) { return a.outcomes.count(o) ? a.outcomes.at(o) : 0L; };
    md += fmt::format("| {}{} | {} | {} | {} | {:.1f}% - {:.1f}% | {} | {} | {} | {} |\n", a.name,
                      std::find(adaptive.begin(), adaptive.end(), a.name) != adaptive.end() ? " (adaptive)" : "",
                      PaperCell(a.paper), Pct(a.mean.mean), SeedInterval(a.mean), 100 * a.min, 100 * a.max, a.trials,
                      outcome("collided"), outcome("timeout"), a.description);
  }
  return md + "\n" + PaperNote(s) + "\n";
}

std::string UsedNames(const std::vector<std::string>& used) {
  std::string out;
  for (std::size_t k = 0; k < used.size(); ++k) out += (k ? ", " : "") + used[k];
  return out;
}

std::string Contrasts(const Summary& s) {
  std::string md = "## Declared contrasts, across learning seeds\n\n";
  md += fmt::format(
      "Declared before the run (in the agent registry), tested on the per-seed paired differences of success rate "
      "(t test across learning seeds). Every adjusted p is Holm's over one family: the {} contrasts of this table, "
      "this run's. No difference is claimed without an equivalence test: the two one-sided t tests (TOST) across "
      "seeds within the declared margin of +-{} points (`eval.equivalence_margin`), also Holm-adjusted over this "
      "table; \"equivalent\" means that test rejects (the 90% interval lies inside the margin). `best:fixed` is, "
      "for each seed, the fixed-module control with the best mean rate on the *other* seeds (so it is not chosen on "
      "the data it is scored on); `best:gate` likewise among the gates other than eq. 3.\n\n",
      s.contrasts.size(), s.contrasts.empty() ? std::string("3") : MarginPoints(s.contrasts.front().margin));
  if (s.learn_seeds < 2) {
    md +=
        "With one learning seed there is no spread across learned systems, so no interval or test can be given "
        "here: the trial-level tests below are conditional on that one system. Set `learn.seeds` to 5 or more.\n\n";
  }
  md +=
      "| contrast | question | mean difference (points) | 95% interval | seeds A better | p | Holm p | "
      "TOST Holm p | reading |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : s.contrasts) {
    const std::string ci =
        c.mean.HasInterval() ? fmt::format("[{}, {}]", Points(c.mean.ci.lo), Points(c.mean.ci.hi)) : std::string("-");
    const std::string reading =
        !c.mean.HasInterval() ? "needs 2 or more learning seeds"
        : c.descriptive_only  ? "descriptive only: an agent of it stopped by its adaptive budget (see Adaptive budget)"
        : c.holm_p < 0.05     ? fmt::format("{} is better (Holm p < 0.05)", c.mean.mean > 0 ? c.a : c.b)
        : c.mean.ci.lo > 0 || c.mean.ci.hi < 0
            ? fmt::format("{} looks better, but not after correcting for {} contrasts", c.mean.mean > 0 ? c.a : c.b,
                          s.contrasts.size())
        : c.mean.sd == 0.0 && c.mean.mean == 0.0 ? "the same on every seed (no spread to test)"
        : c.tost_holm_p < 0.05
            ? fmt::format("equivalent within +-{} points (TOST Holm p < 0.05)", MarginPoints(c.margin))
        : c.margin > 0.0
            ? fmt::format("no difference shown, nor equivalence within +-{} points", MarginPoints(c.margin))
            : "no difference shown";
    md += fmt::format("| {} - {} | {} | {} | {} | {} of {} | {} | {} | {} | {} |\n", c.a, c.b, c.question,
                      Points(c.mean.mean), ci, c.seeds_a_better, c.differences.size(), PValue(c.mean.p),
                      PValue(c.holm_p), PValue(c.tost_holm_p), reading);
  }
  md += "\n";
  for (const auto& c : s.contrasts) {
    if (c.a.rfind("best:", 0) == 0) md += fmt::format("- `{}` per seed: {}\n", c.a, UsedNames(c.a_used));
    if (c.b.rfind("best:", 0) == 0)
      md += fmt::format("- `{}` per seed (in `{} - {}`): {}\n", c.b, c.a, c.b, UsedNames(c.b_used));
  }
  return md + "\n";
}

// What a trial-level comparison says, in words a reader can check against the table.
std::string Verdict(const Comparison& c) {
  const bool above = c.interval.lo > 0, below = c.interval.hi < 0;
  return fmt::format(
      "**{} vs {}**: difference {:+.1f} points, 95% interval {:+.1f} to {:+.1f} points ({}). Of {} paired trials, "
      "{} were won by {} only and {} by {} only; McNemar's exact test on these gives p = {}. Treating the two "
      "samples as independent, Fisher's exact test gives p = {}{}.",
      c.a, c.b, 100 * c.difference, 100 * c.interval.lo, 100 * c.interval.hi,
      c.descriptive_only
          ? std::string("descriptive only: the trials ran until an adaptive stopping rule fired, which these "
                        "fixed-n tests do not allow for")
      : above ? fmt::format("entirely above 0: {} is better", c.a)
      : below ? fmt::format("entirely below 0: {} is better", c.b)
              : "it includes 0: no difference shown",
      c.pairs.N(), c.pairs.a_only, c.a, c.pairs.b_only, c.b, PValue(c.mcnemar_p), PValue(c.fisher_p),
      c.barnard_p ? fmt::format(" and Barnard's exact test p = {}", PValue(*c.barnard_p)) : std::string());
}

std::string TrialLevel(const Summary& s) {
  if (s.seeds.empty()) return "";
  std::string md = fmt::format(
      "## Trial-level tests on learning seed {} (conditional on that one learned system)\n\nThese pair the trials of "
      "one "
      "learned system. They say whether the difference between these two learned policies is real, not whether the "
      "method is better: for that, see the contrasts across seeds above.\n\n",
      s.seeds[0].index);
  for (const auto& c : s.seeds[0].comparisons) md += "- " + Verdict(c) + "\n";
  return md + "\n";
}

std::string Confusion(const RunRecord& r, const DiagnosticsSummary& d) {
  std::string md = fmt::format(
      "Confusion of `{}` (control steps, all seeds; rows: the true behaviour, columns: the module "
      "in control; pinned: the row's steps whose opponent was driven but moved < 2 mm, pressed against a "
      "wall or the robot, a moving behaviour that is physically a stop):\n\n| true behaviour |",
      d.name);
  for (const auto& m : r.modules) md += " " + m + " |";
  md += " pinned |\n|---|";
  for (std::size_t m = 0; m < r.modules.size(); ++m) md += "---|";
  md += "---|\n";
  for (std::size_t b = 0; b < d.confusion.size() && b < r.behaviours.size(); ++b) {
    long row = 0;
    for (long v : d.confusion[b]) row += v;
    md += "| " + r.behaviours[b] + " |";
    for (long v : d.confusion[b])
      md +=
          fmt::format(" {} ({:.0f}%) |", v, row > 0 ? 100.0 * static_cast<double>(v) / static_cast<double>(row) : 0.0);
    md += b < d.pinned_share.size() ? fmt::format(" {} |\n", Pct(d.pinned_share[b])) : std::string(" - |\n");
  }
  return md + "\n";
}

std::string Diagnostics(const RunRecord& r, const Summary& s) {
  if (s.diagnostics.empty()) return "";
  std::string md =
      "## Identification diagnostics\n\nPer control step: is the module in control the module of the opponent's true "
      "behaviour (accuracy; mean over learning seeds with a t interval)? After the true behaviour switches, how many "
      "steps until the right module is in control (Kaplan-Meier median, censored when the trial ends or the behaviour "
      "switches again first)? How spread the gate is (entropy, nats; log 3 = 1.10 is uniform over three modules). "
      "Policy "
      "disagreement is the share of the agent's visited states where the modules' greedy actions are not all the same: "
      "the ceiling on what identification can change. Costly steps are those where the module in control would act "
      "differently from the true behaviour's module.\n\n";
  md +=
      "| agent | accuracy | 95% interval | median latency (steps) | identified within 1 s | switches (censored) | "
      "gate entropy | policy disagreement | costly steps |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& d : s.diagnostics) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} ({}) | {} | {} | {} |\n", d.name, Pct(d.mean_accuracy.mean),
                      SeedInterval(d.mean_accuracy),
                      d.median_latency < 0 ? std::string("never") : std::to_string(d.median_latency),
                      Pct(d.identified_within_30), d.switches, d.censored,
                      d.mean_entropy < 0 ? std::string("-") : fmt::format("{:.2f}", d.mean_entropy),
                      Pct(d.disagreement), Pct(d.costly));
  }
  md += "\n";
  for (const auto& d : s.diagnostics) {
    if (d.mean_entropy >= 0) md += Confusion(r, d);
  }
  if (!s.cross_logloss.empty()) {
    md +=
        "Held-out cross log-loss (nats per step, mean over seeds): each opponent model (row) scored on each "
        "behaviour's "
        "held-out exploration transitions (column), never used for fitting. Down a column, the excess over the "
        "diagonal is the evidence per step that the behaviour gives against that model: the smaller it is, the more "
        "steps any gate needs to tell them apart.\n\n| model |";
    for (const auto& m : r.modules) md += " on " + m + " |";
    md += "\n|---|";
    for (std::size_t m = 0; m < r.modules.size(); ++m) md += "---|";
    md += "\n";
    for (std::size_t i = 0; i < s.cross_logloss.size(); ++i) {
      md += "| " + (i < r.modules.size() ? r.modules[i] : std::to_string(i)) + " |";
      for (std::size_t j = 0; j < s.cross_logloss[i].size(); ++j) {
        const double excess = s.cross_logloss[i][j] - s.cross_logloss[j][j];
        md += i == j ? fmt::format(" {:.4f} |", s.cross_logloss[i][j])
                     : fmt::format(" {:.4f} ({:+.4f}) |", s.cross_logloss[i][j], excess);
      }
      md += "\n";
    }
    md += "\n";
  }
  return md;
}

std::string PerSeed(const Summary& s) {
  if (s.learn_seeds < 2) return "";
  std::string md = "## Per learning seed\n\n| learning seed |";
  for (const auto& a : s.agents) md += " " + a.name + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < s.agents.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t k = 0; k < s.seeds.size(); ++k) {
    md += fmt::format("| {} |", s.seeds[k].index);
    for (const auto& a : s.seeds[k].agents) md += " " + Pct(a.rate) + " |";
    md += "\n";
  }
  return md + "\n";
}

// The units that ran with an adaptive budget: where each stopped and why.
std::string AdaptiveStops(const RunRecord& r) {
  std::string rows;
  std::string baseline;
  double alpha = 0.05;
  for (const auto& seed : r.learn_seeds) {
    for (const auto& a : seed.agents) {
      if (!a.stop) continue;
      baseline = a.stop->baseline;
      alpha = a.stop->alpha;
      rows += fmt::format("| {} | {} | {} | {} - {} | {:.3g} | {} |\n", a.name, seed.index, a.stop->trials,
                          a.stop->agent_wins, a.stop->baseline_wins, a.stop->e_value,
                          a.stop->decided
                              ? (a.stop->agent_wins > a.stop->baseline_wins ? "decided: better" : "decided: worse")
                              : "budget ran out");
    }
  }
  if (rows.empty()) return "";
  return fmt::format(
             "## Adaptive budget\n\nThe gated agents ran their trials in blocks and stopped on a learning seed once "
             "their "
             "paired comparison with {0} was decided: the Beta(1/2, 1/2)-mixture e-value of the discordant pairs "
             "reached "
             "1/alpha = {1:g}. On a seed where the two succeed equally often this happens with probability at most "
             "alpha = "
             "{2:g}, however often one looks (Ville's inequality). Comparisons above use the trials both agents ran; a "
             "rate measured where the rule stopped is biased away from {0}.\n\n"
             "| agent | learning seed | trials run | discordant pairs won - lost | e-value | ended "
             "|\n|---|---|---|---|---|---|\n",
             baseline, 1.0 / alpha, alpha) +
         rows + "\n";
}

std::string Figures(const RunRecord& r, const Summary& s) {
  std::string md = "## Figures\n\n![Success rates](success_rates.png)\n\n";
  if (!s.contrasts.empty())
    md += "Per-seed differences of each declared contrast, with the t interval:\n\n![Contrasts](contrasts.png)\n\n";
  if (!s.diagnostics.empty()) {
    md +=
        "Latency after a switch: the share of switches not yet identified, by steps since the switch (Kaplan-Meier, "
        "all seeds):\n\n![Latency](latency_survival.png)\n\n";
  }
  if (!r.figure.empty()) {
    md += fmt::format(
        "Fig. 5 (ours): trial {} of the {} agent on learning seed 0, paths of robot, ball and opponent.\n\n"
        "![Fig. 5](fig5_paths.png)\n\n",
        r.figure_trial, r.figure_agent);
    md +=
        "Fig. 6 (ours): the gating signals of every module in that trial, with the opponent's true behaviour "
        "beneath.\n\n![Fig. 6](fig6_gates.png)\n\n";
  }
  return md;
}

std::string Timing(const RunRecord& r) {
  std::string md = "## Where the time went\n\n| stage | seconds, all seeds |\n|---|---|\n";
  md += fmt::format(
      "| explore (fitted and held-out episodes) | {:.2f} |\n| plan | {:.2f} |\n| evaluate | {:.2f} |\n| total | {:.2f} "
      "|\n\n",
      r.explore_seconds, r.plan_seconds, r.eval_seconds, r.total_seconds);
  if (r.learn_seeds.empty()) return md;
  md += fmt::format("Planning on learning seed {}:\n\n", r.learn_seeds[0].index);
  md +=
      "| module | form | method | iterations | sweeps | converged | bound on max abs(V - V*) | stored entries | "
      "seconds |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : r.learn_seeds[0].plans) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {:.2g} | {} | {:.3f} |\n", p.name, p.form, p.method,
                      p.iterations, p.sweeps, p.converged ? "yes" : "no", p.error_bound, p.nonzeros, p.seconds);
  }
  return md + "\n";
}

}  // namespace

std::string ReportMarkdown(const RunRecord& r, const Summary& s, bool figures) {
  std::uint64_t explored = 0;
  for (const auto& k : r.learn_seeds) explored += k.explored_transitions;
  std::string md = fmt::format("# {}: multi-module vs one-module learning\n\n", r.name);
  md += fmt::format(
      "Run of `{}` (config hash `{:016x}`, base seed {}, revision `{}`, {} threads{}): {} learning seed(s), "
      "{} trials per agent and seed, {} explored transitions per seed on average. Every number below is "
      "computed from [trials.csv](trials.csv) and the diagnostics in [summary.json](summary.json) in this "
      "folder.\n\n",
      r.config_path, r.config_hash, r.seed, r.revision, r.threads,
      r.ranks > 1 ? fmt::format(" on each of {} MPI ranks", r.ranks) : std::string(), s.learn_seeds, s.trials_per_seed,
      r.learn_seeds.empty() ? 0 : explored / r.learn_seeds.size());
  if (!s.adaptive_agents.empty()) {
    md +=
        "**Adaptive budget.** Some agents stopped their trials on a learning seed once an anytime-valid rule "
        "decided their comparison with a baseline (section Adaptive budget below). That rule's decisions are the "
        "valid tests for them; the intervals and tests elsewhere in this report that involve them are descriptive, "
        "since their rates are measured where the rule fired (biased away from the baseline).\n\n";
  }
  md += Table1(s) + Contrasts(s) + TrialLevel(s) + Diagnostics(r, s) + SelfAssignmentMarkdown(r, s) + PerSeed(s) +
        AdaptiveStops(r);
  if (figures) md += Figures(r, s);
  md += Timing(r);
  md += "## Settings\n\n```\n" + r.config_dump + "```\n";
  return md;
}

}  // namespace mmrl::reports
