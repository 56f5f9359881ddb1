#include "reports/report_writer.h"

#include "reports/atomic_file.h"
#include "reports/subprocess.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#ifndef MMRL_SOURCE_DIR
#define MMRL_SOURCE_DIR "."
#endif

namespace mmrl::reports {
namespace {

namespace fs = std::filesystem;

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", c);
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string Pct(double v) { return fmt::format("{:.1f}%", 100.0 * v); }
std::string Range(const Interval& i) { return fmt::format("[{:.1f}%, {:.1f}%]", 100.0 * i.lo, 100.0 * i.hi); }
std::string PValue(double p) {
  if (p <= 0.0) return "< 1e-300";  // below double precision
  return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p);
}

long TrialsPerAgent(const RunRecord& r) { return r.agents.empty() ? 0 : static_cast<long>(r.agents.front().trials.size()); }

std::string PaperCell(const AgentSummary& a) {
  if (!a.paper) return "-";
  return fmt::format("{:.0f}% (n = {})", 100.0 * static_cast<double>(a.paper->successes) / static_cast<double>(a.paper->trials),
                     a.paper->trials);
}

// The paper's own contrasts, tested on its own counts (they are typed once, in the agent registry).
std::string PaperNote(const Summary& s) {
  std::string out;
  for (const auto& c : s.comparisons) {
    if (!c.paper_fisher_p) continue;
    const AgentSummary *a = nullptr, *b = nullptr;
    for (const auto& x : s.agents) {
      if (x.name == c.a) a = &x;
      if (x.name == c.b) b = &x;
    }
    out += fmt::format("The paper's {} vs {} ({}/{} vs {}/{}) is {} on its own (Fisher's exact p = {:.3f}).\n", c.a, c.b,
                       a->paper->successes, a->paper->trials, b->paper->successes, b->paper->trials,
                       *c.paper_fisher_p < 0.05 ? "significant" : "not significant", *c.paper_fisher_p);
  }
  return out;
}

std::string TrialsCsv(const RunRecord& r) {
  std::string out = "agent,trial,seed,outcome,steps,collided,final_ball_distance,final_opponent_distance\n";
  for (const auto& a : r.agents) {
    for (std::size_t i = 0; i < a.trials.size(); ++i) {
      const auto& t = a.trials[i];
      out += fmt::format("{},{},{},{},{},{},{:.17g},{:.17g}\n", a.name, i, t.seed, t.outcome,
                         t.steps, t.collided ? 1 : 0, t.final_ball_distance, t.final_opponent_distance);
    }
  }
  return out;
}

std::string TraceCsv(const RunRecord& r) {
  const std::size_t M = r.modules.size();
  std::string out = "step,robot_x,robot_y,robot_theta,ball_x,ball_y,opp_x,opp_y,behaviour,module";
  for (std::size_t m = 0; m < M; ++m) out += fmt::format(",gate_{}", r.modules[m]);
  out += "\n";
  for (const auto& s : r.figure) {
    out += fmt::format("{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{},{}", s.step, s.robot_x, s.robot_y,
                       s.robot_theta, s.ball_x, s.ball_y, s.opp_x, s.opp_y, s.behaviour, s.module);
    for (std::size_t m = 0; m < M; ++m) out += fmt::format(",{:.6g}", m < s.gates.size() ? s.gates[m] : 0.0);
    out += "\n";
  }
  return out;
}

std::string SummaryJson(const RunRecord& r, const Summary& s) {
  std::string out = "{\n";
  out += fmt::format("  \"name\": {},\n  \"config\": {},\n  \"config_hash\": \"{:016x}\",\n  \"seed\": {},\n",
                     JsonString(r.name), JsonString(r.config_path), r.config_hash, r.seed);
  out += fmt::format("  \"revision\": {},\n  \"threads\": {},\n  \"trials_per_agent\": {},\n", JsonString(r.revision),
                     r.threads, TrialsPerAgent(r));
  out += fmt::format("  \"explored_transitions\": {},\n", r.explored_transitions);
  out += fmt::format("  \"field\": {{\"width\": {}, \"length\": {}}},\n  \"control_period\": {},\n", r.field_width,
                     r.field_length, r.control_period);
  out += "  \"behaviours\": [";
  for (std::size_t i = 0; i < r.behaviours.size(); ++i) out += (i ? ", " : "") + JsonString(r.behaviours[i]);
  out += "],\n  \"modules\": [";
  for (std::size_t i = 0; i < r.modules.size(); ++i) out += (i ? ", " : "") + JsonString(r.modules[i]);
  out += "],\n  \"module_of_behaviour\": [";
  for (std::size_t i = 0; i < r.module_of_behaviour.size(); ++i) out += fmt::format("{}{}", i ? ", " : "", r.module_of_behaviour[i]);
  out += "],\n";
  out += fmt::format("  \"timings_seconds\": {{\"explore\": {:.3f}, \"plan\": {:.3f}, \"evaluate\": {:.3f}, \"total\": {:.3f}}},\n",
                     r.explore_seconds, r.plan_seconds, r.eval_seconds, r.total_seconds);
  out += "  \"planning\": [";
  for (std::size_t i = 0; i < r.plans.size(); ++i) {
    const auto& p = r.plans[i];
    out += fmt::format("{}\n    {{\"module\": {}, \"form\": {}, \"method\": {}, \"iterations\": {}, \"sweeps\": {}, "
                       "\"converged\": {}, \"residual\": {:.3g}, \"error_bound\": {:.3g}, \"nonzeros\": {}, \"seconds\": {:.4f}}}",
                       i ? "," : "", JsonString(p.name), JsonString(p.form), JsonString(p.method), p.iterations, p.sweeps,
                       p.converged ? "true" : "false", p.residual, p.error_bound, p.nonzeros, p.seconds);
  }
  out += "\n  ],\n  \"agents\": [";
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const auto& a = s.agents[i];
    out += fmt::format("{}\n    {{\"agent\": {}, \"successes\": {}, \"trials\": {}, \"rate\": {:.6f}, \"wilson95\": [{:.6f}, {:.6f}], "
                       "\"collided\": {}, \"timeouts\": {}, \"invalid\": {}, \"mean_steps_success\": {:.2f}, \"paper\": {}}}",
                       i ? "," : "", JsonString(a.name), a.successes, a.trials, a.rate, a.wilson.lo, a.wilson.hi,
                       a.Outcome("collided"), a.Outcome("timeout"), a.Outcome("invalid"), a.mean_steps_success,
                       a.paper ? fmt::format("{{\"successes\": {}, \"trials\": {}}}", a.paper->successes, a.paper->trials)
                               : std::string("null"));
  }
  out += "\n  ],\n  \"comparisons\": [";
  for (std::size_t i = 0; i < s.comparisons.size(); ++i) {
    const auto& c = s.comparisons[i];
    out += fmt::format("{}\n    {{\"a\": {}, \"b\": {}, \"difference\": {:.6f}, \"newcombe95\": [{:.6f}, {:.6f}], "
                       "\"fisher_p\": {:.6g}, \"mcnemar_p\": {:.6g}, \"pairs\": {{\"both\": {}, \"a_only\": {}, \"b_only\": {}, \"neither\": {}}}}}",
                       i ? "," : "", JsonString(c.a), JsonString(c.b), c.difference, c.interval.lo, c.interval.hi,
                       c.fisher_p, c.mcnemar_p, c.pairs.both, c.pairs.a_only, c.pairs.b_only, c.pairs.neither);
  }
  out += fmt::format("\n  ],\n  \"figure_agent\": {},\n  \"figure_trial\": {}\n}}\n", JsonString(r.figure_agent), r.figure_trial);
  return out;
}

// What a comparison says, in words a reader can check against the table.
std::string Verdict(const Comparison& c) {
  const bool above = c.interval.lo > 0, below = c.interval.hi < 0;
  return fmt::format(
      "**{} vs {}**: difference {:+.1f} points, 95% interval {:+.1f} to {:+.1f} points ({}). Of {} paired trials, "
      "{} were won by {} only and {} by {} only; McNemar's exact test on these gives p = {}. Treating the two "
      "samples as independent, Fisher's exact test gives p = {}.",
      c.a, c.b, 100 * c.difference, 100 * c.interval.lo, 100 * c.interval.hi,
      above ? fmt::format("entirely above 0: {} is better", c.a)
            : below ? fmt::format("entirely below 0: {} is better", c.b) : "it includes 0: no difference shown",
      c.pairs.N(), c.pairs.a_only, c.a, c.pairs.b_only, c.b, PValue(c.mcnemar_p), PValue(c.fisher_p));
}

std::string ReportMarkdown(const RunRecord& r, const Summary& s, bool figures) {
  std::string md = fmt::format("# {}: multi-module vs one-module learning\n\n", r.name);
  md += fmt::format("Run of `{}` (config hash `{:016x}`, base seed {}, revision `{}`), {} trials per agent on the "
                    "same seeds, {} explored transitions. Every number below is computed from `trials.csv` in this "
                    "folder.\n\n",
                    r.config_path, r.config_hash, r.seed, r.revision, TrialsPerAgent(r), r.explored_transitions);
  md += "## Table 1, the paper's and ours\n\n| system | paper | ours | 95% Wilson interval | n | collided | timeout |\n|---|---|---|---|---|---|---|\n";
  for (const auto& a : s.agents) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", a.name, PaperCell(a), Pct(a.rate), Range(a.wilson), a.trials,
                      a.Outcome("collided"), a.Outcome("timeout"));
  }
  md += "\n" + PaperNote(s) + "\n";
  md += "## Tests\n\n";
  for (const auto& c : s.comparisons) md += "- " + Verdict(c) + "\n";
  if (figures) {
    md += "\n## Figures\n\n![Success rates](success_rates.png)\n\n";
    md += fmt::format("Fig. 5 (ours): trial {} of the {} agent, paths of robot, ball and opponent.\n\n"
                      "![Fig. 5](fig5_paths.png)\n\n",
                      r.figure_trial, r.figure_agent);
    md += "Fig. 6 (ours): the gating signals of every module in that trial, with the opponent's true behaviour "
          "beneath.\n\n![Fig. 6](fig6_gates.png)\n";
  }
  md += "\n## Where the time went\n\n| stage | seconds |\n|---|---|\n";
  md += fmt::format("| explore | {:.2f} |\n| plan | {:.2f} |\n| evaluate | {:.2f} |\n| total | {:.2f} |\n\n",
                    r.explore_seconds, r.plan_seconds, r.eval_seconds, r.total_seconds);
  md += "| module | form | method | iterations | sweeps | converged | bound on max abs(V - V*) | stored entries | seconds |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : r.plans) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {:.2g} | {} | {:.3f} |\n", p.name, p.form, p.method, p.iterations,
                      p.sweeps, p.converged ? "yes" : "no", p.error_bound, p.nonzeros, p.seconds);
  }
  md += "\n## Settings\n\n```\n" + r.config_dump + "```\n";
  return md;
}

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

std::string ReportHtml(const RunRecord& r, const Summary& s, bool figures) {
  std::string h = "<!doctype html><html><head><meta charset=\"utf-8\"><title>" + Escape(r.name) +
                  " report</title><style>body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}"
                  "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:.3em .6em;text-align:right}"
                  "th{background:#eee}img{max-width:100%}code,pre{background:#f6f6f6}</style></head><body>\n";
  h += fmt::format("<h1>{}: multi-module vs one-module learning</h1>\n<p>Run of <code>{}</code>, config hash <code>{:016x}</code>, "
                   "base seed {}, revision <code>{}</code>; {} trials per agent on the same seeds; computed from "
                   "<a href=\"trials.csv\">trials.csv</a>.</p>\n",
                   Escape(r.name), Escape(r.config_path), r.config_hash, r.seed, Escape(r.revision),
                   TrialsPerAgent(r));
  h += "<h2>Table 1, the paper's and ours</h2>\n<table><tr><th>system</th><th>paper</th><th>ours</th><th>95% Wilson interval</th><th>n</th><th>collided</th><th>timeout</th></tr>\n";
  for (const auto& a : s.agents) {
    const std::string paper = PaperCell(a);
    h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", a.name,
                     paper, Pct(a.rate), Range(a.wilson), a.trials, a.Outcome("collided"), a.Outcome("timeout"));
  }
  h += "</table>\n<p>" + Escape(PaperNote(s)) + "</p>\n<h2>Tests</h2>\n<ul>\n";
  for (const auto& c : s.comparisons) {
    std::string v = Verdict(c);
    for (std::size_t p; (p = v.find("**")) != std::string::npos;) v.replace(p, 2, "");
    h += "<li>" + Escape(v) + "</li>\n";
  }
  h += "</ul>\n";
  if (figures) {
    h += "<h2>Figures</h2>\n<img src=\"success_rates.png\" alt=\"success rates\">\n";
    h += fmt::format("<p>Fig. 5 (ours): trial {} of the {} agent.</p><img src=\"fig5_paths.png\" alt=\"Fig. 5\">\n", r.figure_trial, Escape(r.figure_agent));
    h += "<p>Fig. 6 (ours): gating signals, true behaviour beneath.</p><img src=\"fig6_gates.png\" alt=\"Fig. 6\">\n";
  }
  h += fmt::format("<h2>Where the time went</h2><p>explore {:.2f} s, plan {:.2f} s, evaluate {:.2f} s, total {:.2f} s.</p>\n",
                   r.explore_seconds, r.plan_seconds, r.eval_seconds, r.total_seconds);
  h += "<h2>Settings</h2><pre>" + Escape(r.config_dump) + "</pre>\n</body></html>\n";
  return h;
}

}  // namespace

ReportFiles WriteReport(const RunRecord& r, const Summary& s, const std::string& dir, const std::string& python) {
  fs::create_directories(dir);
  ReportFiles files;
  files.dir = dir;
  const fs::path d(dir);
  WriteFileAtomically((d / "trials.csv").string(), TrialsCsv(r));
  WriteFileAtomically((d / "figure_trace.csv").string(), TraceCsv(r));
  WriteFileAtomically((d / "summary.json").string(), SummaryJson(r, s));
  if (!python.empty()) {
    const ProgramResult plot = RunProgram({python, std::string(MMRL_SOURCE_DIR) + "/reports/plot_figures.py", dir});
    files.figures = plot.exit_code == 0;
    if (!files.figures) files.figure_message = plot.output.empty() ? "could not run " + python : plot.output;
  }
  WriteFileAtomically((d / "report.md").string(), ReportMarkdown(r, s, files.figures));
  WriteFileAtomically((d / "report.html").string(), ReportHtml(r, s, files.figures));
  return files;
}

}  // namespace mmrl::reports
