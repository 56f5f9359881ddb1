#include "reports/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "reports/atomic_file.h"
#include "reports/output_folder.h"
#include "reports/report_parts.h"
#include "reports/subprocess.h"

#ifndef MMRL_SOURCE_DIR
#define MMRL_SOURCE_DIR "."
#endif

namespace mmrl::reports {
namespace {

std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); }

std::string Setting(const SweepPointRecord& p, const std::string& key) {
  for (const auto& [k, v] : p.settings) {
    if (k == key) return v;
  }
  return "";
}

const SweepPointRecord* Point(const SweepRecord& sweep, int index) {
  for (const auto& p : sweep.points) {
    if (p.index == index) return &p;
  }
  return nullptr;
}

std::string Csv(const SweepRecord& sweep, const SweepSummary& s) {
  std::string out = "point,id";
  for (const auto& a : sweep.axes) out += "," + a;
  out +=
      ",agent,learn_seeds,trials_per_seed,rate,rate_lo,rate_hi,accuracy,accuracy_lo,accuracy_hi,pooled_successes,"
      "pooled_trials,pooled_wilson_lo,pooled_wilson_hi,pooled_clopper_pearson_lo,pooled_clopper_pearson_hi";
  for (const auto& b : s.baselines) {
    for (const char* f : {"diff", "diff_lo", "diff_hi", "p", "holm_p", "bh_p"}) out += fmt::format(",{}_{}", b, f);
  }
  out +=
      ",min_trials,max_trials,adaptive_baseline,adaptive_seeds_decided,adaptive_log_e,adaptive_ebh,"
      "median_switch_latency_steps,identified_within_30\n";
  for (const auto& c : s.cells) {
    const SweepPointRecord* p = Point(sweep, c.point);
    out += fmt::format("{},\"{}\"", c.point, p ? p->id : "");
    for (const auto& a : sweep.axes) out += "," + (p ? Setting(*p, a) : "");
    const auto lo = [](const MeanInterval& m) { return m.HasInterval() ? Num(std::max(0.0, m.ci.lo)) : std::string(); };
    const auto hi = [](const MeanInterval& m) { return m.HasInterval() ? Num(std::min(1.0, m.ci.hi)) : std::string(); };
    out += fmt::format(",{},{},{},{},{},{}", c.agent, c.rate.n, c.trials, Num(c.rate.mean), lo(c.rate), hi(c.rate));
    out += c.accuracy.n > 0 ? fmt::format(",{},{},{}", Num(c.accuracy.mean), lo(c.accuracy), hi(c.accuracy))
                            : std::string(",,,");
    out += fmt::format(",{},{},{},{},{},{}", c.pooled_successes, c.pooled_trials, Num(c.wilson.lo), Num(c.wilson.hi),
                       Num(c.clopper_pearson.lo), Num(c.clopper_pearson.hi));
    for (const auto& b : s.baselines) {
      const SweepContrast* v = nullptr;
      for (const auto& x : c.vs) {
        if (x.baseline == b) v = &x;
      }
      if (!v) {
        out += ",,,,,,";
        continue;
      }
      const MeanInterval& m = v->contrast.mean;
      out += fmt::format(",{},{},{},{},{},{}", Num(m.mean), m.HasInterval() ? Num(m.ci.lo) : "",
                         m.HasInterval() ? Num(m.ci.hi) : "", Num(m.p), Num(v->holm_p), Num(v->bh_p));
    }
    out += fmt::format(",{},{}", c.min_trials, c.max_trials);
    out += c.stop ? fmt::format(",{},{},{},{}", c.stop->baseline, c.stop->decided, Num(c.stop->log_e), Num(c.stop->ebh))
                  : std::string(",,,,");
    out += c.accuracy.n > 0 ? fmt::format(",{},{}", c.median_latency, Num(c.identified_within_30)) : std::string(",,");
    out += "\n";
  }
  return out;
}

// A CSV field in double quotes, inner quotes doubled (RFC 4180).
std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string DeclaredCsv(const SweepRecord& sweep, const SweepSummary& s) {
  std::string out = "point,id";
  for (const auto& a : sweep.axes) out += "," + a;
  out +=
      ",a,b,question,learn_seeds,seeds_a_better,diff,diff_lo,diff_hi,p,holm_p_sweep,equivalence_margin,tost_p,"
      "tost_holm_p_sweep,descriptive_only,a_used,b_used\n";
  for (const auto& d : s.declared) {
    const SweepPointRecord* p = Point(sweep, d.point);
    for (const auto& c : d.contrasts) {
      std::string a_used, b_used;
      for (const auto& u : c.a_used) a_used += (a_used.empty() ? "" : " ") + u;
      for (const auto& u : c.b_used) b_used += (b_used.empty() ? "" : " ") + u;
      out += fmt::format("{},{}", d.point, Quoted(p ? p->id : ""));
      for (const auto& a : sweep.axes) out += "," + Quoted(p ? Setting(*p, a) : std::string());
      const bool interval = c.mean.HasInterval();
      out += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", c.a, c.b, Quoted(c.question),
                         c.differences.size(), c.seeds_a_better, Num(c.mean.mean), interval ? Num(c.mean.ci.lo) : "",
                         interval ? Num(c.mean.ci.hi) : "", Num(c.mean.p), Num(c.holm_p), Num(c.margin), Num(c.tost_p),
                         Num(c.tost_holm_p), c.descriptive_only ? 1 : 0, a_used, b_used);
    }
  }
  return out;
}

std::string PValue(double p) {
  if (std::isnan(p)) return "-";
  return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p);
}

// Self module assignment at every point that ran it: modules created against the true number,
// purity and ARI, t intervals across the point's learning seeds.
std::string SelfAssignmentCsv(const SweepRecord& sweep) {
  std::string out = "point,point_id,learn_seed,behaviours,modules,purity,worst_purity,ari\n";
  for (const auto& p : sweep.points) {
    const auto a = SummariseSelfAssignment(p.run);
    if (!a) continue;
    for (std::size_t k = 0; k < a->modules.size(); ++k) {
      out += fmt::format("{},{},{},{},{},{},{},{}\n", p.index, Quoted(p.id), a->seeds[k], a->behaviours, a->modules[k],
                         Num(a->purity[k]), Num(a->worst_purity[k]), Num(a->ari[k]));
    }
  }
  return out;
}

std::string SelfAssignmentTable(const SweepRecord& sweep) {
  std::string md;
  auto ci = [](const MeanInterval& m) {
    return m.HasInterval() ? fmt::format("{:.3f} [{:.3f}, {:.3f}]", m.mean, m.ci.lo, m.ci.hi)
                           : fmt::format("{:.3f}", m.mean);
  };
  for (const auto& p : sweep.points) {
    const auto a = SummariseSelfAssignment(p.run);
    if (!a) continue;
    if (md.empty()) {
      md = "\n## Self module assignment at every point\n\nModules created from the unlabelled stream "
           "(learn.assignment: self) against the true number of behaviours; purity and adjusted Rand index against the "
           "true labels (used for this report only), mean and t interval across learning seeds. Per seed in "
           "self_assignment.csv; the self-assignment agent's success is in the sweep table.\n\n| point | settings | "
           "behaviours | modules | seeds with the true number | purity | ARI |\n|---|---|---|---|---|---|---|\n";
    }
    md += fmt::format("| {} | {} | {} | {} | {} of {} | {} | {} |\n", p.index, p.id, a->behaviours, ci(a->mean_modules),
                      a->seeds_right_count, a->modules.size(), ci(a->mean_purity), ci(a->mean_ari));
  }
  return md;
}

// The title, the run's provenance, how to read the numbers, and the hypotheses per baseline.
std::string Header(const SweepRecord& sweep, const SweepSummary& s) {
  std::string md =
      fmt::format("# Sweep {}: {} points over {}\n\n", sweep.name, sweep.points.size(),
                  sweep.axes.empty() ? std::string("(no axes)") : fmt::format("{}", fmt::join(sweep.axes, " x ")));
  md += fmt::format(
      "Base config `{}`, base seed {}, revision `{}`; {} learning seed(s) per point, the same trial seeds "
      "at every point (common random numbers); {:.1f} s. {}\n\n",
      sweep.base_config, sweep.seed, sweep.revision, s.learn_seeds, sweep.seconds, sweep.reuse);
  if (!sweep.sweep_text.empty())
    md += "```\n" + sweep.sweep_text + (sweep.sweep_text.back() == '\n' ? "" : "\n") + "```\n\n";
  md +=
      "Rates and differences are means over learning seeds with Student t 95% intervals across seeds; p-values test "
      "the per-seed paired differences and are adjusted over every point and gated agent of the sweep, per baseline: "
      "Holm (family-wise error) and Benjamini-Hochberg (false discovery rate). `best:fixed` is, per seed, the fixed "
      "module with the best mean on the other seeds. A cell marked * is better than the baseline after Holm (p < "
      "0.05), "
      "one marked - worse. sweep.csv also has each cell's pooled counts with Wilson and Clopper-Pearson intervals, "
      "for reference only: they treat the trials of a learned system as independent evidence about the method.\n\n";
  for (const auto& [b, n] : s.hypotheses) {
    md += fmt::format(
        "Against {}: {} distinct results among {} cells (points with identical per-seed results count "
        "once in the adjustment).\n",
        b, n, s.cells.size());
  }
  return md;
}

// The agents that do not read gate.*: once per learning seed, or per point when the sweep varies more.
std::string Baselines(const SweepRecord& sweep, const SweepSummary& s) {
  std::string md;
  const auto interval = [](const AgentAcross& b) {
    return b.mean.HasInterval()
               ? fmt::format("[{:.1f}%, {:.1f}%]", 100 * std::max(0.0, b.mean.ci.lo), 100 * std::min(1.0, b.mean.ci.hi))
               : std::string("-");
  };
  const bool gate_only =
      std::all_of(sweep.axes.begin(), sweep.axes.end(), [](const std::string& a) { return a.rfind("gate.", 0) == 0; });
  if (gate_only) {
    md +=
        "\n## Baselines (they do not read gate.*: evaluated once per learning seed)\n\n| agent | rate | 95% interval "
        "|\n|---|---|---|\n";
    for (const auto& b : s.baseline_rates)
      md += fmt::format("| {} | {:.1f}% | {} |\n", b.name, 100 * b.mean.mean, interval(b));
  } else {  // the sweep varies what the baselines learn or face: they differ by point
    md +=
        "\n## Baselines at every point (the sweep varies more than gate.*, so they learn and act anew at each)\n\n"
        "| point | settings | agent | rate | 95% interval |\n|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < s.baseline_rates_by_point.size() && i < sweep.points.size(); ++i) {
      for (const auto& b : s.baseline_rates_by_point[i]) {
        md += fmt::format("| {} | {} | {} | {:.1f}% | {} |\n", sweep.points[i].index, sweep.points[i].id, b.name,
                          100 * b.mean.mean, interval(b));
      }
    }
  }
  return md;
}

// How the adaptive budgets stopped (empty without them).
std::string AdaptiveSection(const SweepSummary& s) {
  std::string md;
  const bool adaptive = s.adaptive_hypotheses > 0;
  const std::string& stop_baseline = s.adaptive_baseline;
  const double stop_alpha = s.adaptive_alpha;
  if (adaptive) {
    md += fmt::format(
        "\n## Adaptive budgets\n\nGated agents ran their trials in blocks and stopped on a learning seed once their "
        "paired comparison with {0} was decided: a Beta(1/2, 1/2)-mixture e-process on the discordant pairs reached "
        "1/alpha = {1:g}. By Ville's inequality a seed on which the agent and {0} succeed equally often stops decided "
        "with probability at most alpha = {2:g}, whenever one looks (checked by simulation in "
        "tests/bench/experiment/sequential_test.cpp). Column `vs {0} (anytime)` gives the seeds decided (and those of "
        "them the agent won), log E summed over the seeds (the e-values of independent learning seeds multiply, to "
        "test \"equal to {0} on every learned system\") and its e-BH level over the {3} distinct cells: a cell is "
        "decided at false discovery rate {2:g} when that level is at most {2:g}, under any dependence between cells. "
        "Gated trials run: {4} of {5} ({6:.0f}%). The other columns compare on the trials both agents ran on each seed "
        "(n below); a rate measured where a rule stopped is biased away from {0}, so they are descriptive: their "
        "t tests are not valid for stopped seeds and the table marks none of them (the anytime column carries the "
        "decision, marked * when e-BH decides it). In the heatmap such a cell is marked E (e: worse) instead.\n",
        stop_baseline, 1.0 / stop_alpha, stop_alpha, s.adaptive_hypotheses, s.adaptive_trials_run, s.adaptive_budget,
        s.adaptive_budget > 0
            ? 100.0 * static_cast<double>(s.adaptive_trials_run) / static_cast<double>(s.adaptive_budget)
            : 0.0);
  }
  return md;
}

// One row per (point, gated agent): its rate, identification and contrasts with each baseline.
std::string SweepTable(const SweepRecord& sweep, const SweepSummary& s) {
  const bool adaptive = s.adaptive_hypotheses > 0;
  const std::string& stop_baseline = s.adaptive_baseline;
  std::string md;
  md += "\n## Sweep table\n\n| point | settings | agent | success | 95% interval | n (seeds x trials) | identified |";
  for (const auto& b : s.baselines) md += fmt::format(" vs {} (points, Holm p, BH p) |", b);
  if (adaptive) md += fmt::format(" vs {} (anytime: decided, log E, e-BH) |", stop_baseline);
  md += "\n|---|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < s.baselines.size() + (adaptive ? 1 : 0); ++i) md += "---|";
  md += "\n";
  for (const auto& c : s.cells) {
    const SweepPointRecord* p = Point(sweep, c.point);
    const std::string n = c.min_trials == c.max_trials
                              ? fmt::format("{} x {}", c.rate.n, c.max_trials)
                              : fmt::format("{} x {}-{}", c.rate.n, c.min_trials, c.max_trials);
    md += fmt::format("| {} | {} | {} | {:.1f}% | {} | {} | {} |", c.point, p ? p->id : "", c.agent, 100 * c.rate.mean,
                      c.rate.HasInterval() ? fmt::format("[{:.1f}, {:.1f}]", 100 * std::max(0.0, c.rate.ci.lo),
                                                         100 * std::min(1.0, c.rate.ci.hi))
                                           : "-",
                      n, c.accuracy.n > 0 ? fmt::format("{:.1f}%", 100 * c.accuracy.mean) : "-");
    for (const auto& v : c.vs) {
      const MeanInterval& m = v.contrast.mean;
      // No mark on a cell with an adaptive budget: a t test on seeds stopped where they looked
      // decided is not valid (its differences are biased away from the baseline); the anytime
      // column decides it.
      const char* mark = !c.stop && v.holm_p < 0.05 ? (m.mean > 0 ? " *" : " -") : "";
      md += fmt::format(" {:+.1f}{} ({}, {}) |", 100 * m.mean, mark, PValue(v.holm_p), PValue(v.bh_p));
    }
    if (adaptive) {
      md += c.stop
                ? fmt::format(" {}/{} ({} won), {:.1f}, {}{} |", c.stop->decided, c.stop->seeds, c.stop->agent_better,
                              c.stop->log_e, PValue(c.stop->ebh), c.stop->ebh <= c.stop->alpha ? " *" : "")
                : " - |";
    }
    md += "\n";
  }
  return md;
}

// The run report's declared contrasts at every point (empty without any).
std::string DeclaredSection(const SweepRecord& sweep, const SweepSummary& s) {
  std::string md;
  if (std::any_of(s.declared.begin(), s.declared.end(), [](const SweepDeclared& d) { return !d.contrasts.empty(); })) {
    md += fmt::format(
        "\n## Declared contrasts at every point\n\nThe run report's declared contrasts (the agent "
        "registry's: are the modules competent, do the gate's choices carry information, ...) at each "
        "point, over its learning seeds. Both adjusted p's are Holm's over one family, all {} distinct results of "
        "the sweep: the t test's, and the equivalence test's (TOST within the point's eval.equivalence_margin; "
        "below 0.05 the contrast is equivalent within the margin, the only reading of no difference). Every row "
        "is in sweep_contrasts.csv.\n\n| point | settings | contrast | mean difference (points) | 95% "
        "interval | seeds A better | p | Holm p (sweep) | TOST Holm p (sweep) "
        "|\n|---|---|---|---|---|---|---|---|---|\n",
        s.declared_hypotheses);
    for (const auto& d : s.declared) {
      const SweepPointRecord* p = Point(sweep, d.point);
      for (const auto& c : d.contrasts) {
        const std::string interval = c.mean.HasInterval()
                                         ? fmt::format("[{:+.1f}, {:+.1f}]", 100 * c.mean.ci.lo, 100 * c.mean.ci.hi)
                                         : std::string("- (one seed)");
        md += fmt::format("| {} | {} | {} - {} | {:+.1f} | {} | {} of {} | {} | {}{} | {} |\n", d.point, p ? p->id : "",
                          c.a, c.b, 100 * c.mean.mean, interval, c.seeds_a_better, c.differences.size(),
                          PValue(c.mean.p), PValue(c.holm_p), c.descriptive_only ? " (descriptive: adaptive stop)" : "",
                          PValue(c.tost_holm_p));
      }
    }
  }
  return md;
}

std::string Markdown(const SweepRecord& sweep, const SweepSummary& s, bool figures) {
  std::string md = Header(sweep, s) + Baselines(sweep, s) + AdaptiveSection(s) + SweepTable(sweep, s) +
                   DeclaredSection(sweep, s) + SelfAssignmentTable(sweep);
  if (figures) {
    md += "\n## Figures\n\nThe data behind each figure is the CSV of the same name.\n\n";
    for (const auto& agent : s.gated_agents) {
      md += fmt::format(
          "![success of {0}](heatmap_success_{0}.png)\n\n![identification of {0}](heatmap_accuracy_{0}.png)\n\n"
          "![lines of {0}](lines_{0}.png)\n\n",
          agent);
    }
  }
  return md;
}

}  // namespace

ReportFiles WriteSweepReport(const SweepRecord& sweep, const SweepSummary& s, const std::string& dir,
                             const std::string& python) {
  namespace fs = std::filesystem;
  OutputFolder folder(dir, "the report of sweep '" + sweep.name + "'");
  ReportFiles files;
  files.dir = dir;
  const fs::path d(dir);
  WriteFileAtomically((d / "sweep.csv").string(), Csv(sweep, s));
  WriteFileAtomically((d / "sweep_contrasts.csv").string(), DeclaredCsv(sweep, s));
  if (const std::string self = SelfAssignmentCsv(sweep); self.find('\n') + 1 < self.size()) {
    WriteFileAtomically((d / "self_assignment.csv").string(), self);
  }
  std::string axes;
  for (const auto& a : sweep.axes) axes += (axes.empty() ? "" : ", ") + JsonString(a);
  std::string gated;
  for (const auto& a : s.gated_agents) gated += (gated.empty() ? "" : ", ") + JsonString(a);
  WriteFileAtomically(
      (d / "sweep.json").string(),
      fmt::format("{{\"name\": {}, \"base_config\": {}, \"revision\": {}, \"seed\": {}, \"learn_seeds\": {}, "
                  "\"axes\": [{}], \"gated_agents\": [{}], \"points\": {}, \"seconds\": {:.3f}}}\n",
                  JsonString(sweep.name), JsonString(sweep.base_config), JsonString(sweep.revision), sweep.seed,
                  s.learn_seeds, axes, gated, sweep.points.size(), sweep.seconds));
  DrawFigures(python, "plot_sweep.py", dir, files);
  WriteMarkdownAndHtml(dir, "sweep", Markdown(sweep, s, files.figures), "sweep " + sweep.name);
  folder.Done();
  return files;
}

}  // namespace mmrl::reports
