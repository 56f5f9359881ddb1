// The machine-readable files of a report folder: trials.csv, figure_trace.csv, survival.csv and
// summary.json.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reports/record_csv.h"
#include "reports/report_parts.h"

namespace mmrl::reports {
namespace {

// A JSON number; NaN and infinities (no interval, no test) become null.
std::string Num(double v, const char* format = "{:.6g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string("null");
}

std::string Ci(const MeanInterval& m) {
  return m.HasInterval() ? fmt::format("[{}, {}]", Num(m.ci.lo), Num(m.ci.hi)) : std::string("null");
}

// The t interval of a rate, clipped to [0, 1].
std::string RateCi(const MeanInterval& m) {
  return m.HasInterval() ? fmt::format("[{}, {}]", Num(std::max(0.0, m.ci.lo)), Num(std::min(1.0, m.ci.hi)))
                         : std::string("null");
}

template <class T, class F>
std::string List(const std::vector<T>& v, F f) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + f(v[i]);
  return out + "]";
}

std::string Matrix(const std::vector<std::vector<long>>& m) {
  return List(m, [](const std::vector<long>& row) { return List(row, [](long v) { return std::to_string(v); }); });
}

std::string Names(const std::vector<std::string>& v) {
  return List(v, [](const std::string& s) { return JsonString(s); });
}

}  // namespace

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

std::string TrialsCsv(const RunRecord& r) {
  std::string out = "learn_seed,agent,trial," + CsvHeader<TrialRecord>() + "\n";
  for (const auto& seed : r.learn_seeds) {
    for (const auto& a : seed.agents) {
      for (std::size_t i = 0; i < a.trials.size(); ++i) {
        out += fmt::format("{},{},{},", seed.index, CsvText(a.name), i) + CsvRow(a.trials[i]) + "\n";
      }
    }
  }
  return out;
}

std::string TraceCsv(const RunRecord& r) {
  CsvSpread gates{{"gates", {}}};
  for (const auto& m : r.modules) gates["gates"].push_back("gate_" + m);
  std::string out = CsvHeader<TraceRow>(gates) + "\n";
  for (const auto& s : r.figure) out += CsvRow(s, gates) + "\n";
  return out;
}

std::string SurvivalCsv(const Summary& s) {
  std::string out = "agent,steps,survival,at_risk\n";
  for (const auto& d : s.diagnostics) {
    out += fmt::format("{},0,1,{}\n", d.name, d.switches);
    for (const auto& p : d.latency) out += fmt::format("{},{},{:.6f},{}\n", d.name, p.time + 1, p.survival, p.at_risk);
  }
  return out;
}

namespace {

// summary.json's agents across the seeds, each "\n    {...}" after a comma from the second on.
std::string AgentItems(const Summary& s) {
  std::string items;

  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const auto& a = s.agents[i];
    const Interval w = a.trials > 0 ? Wilson(a.successes, a.trials) : Interval{};
    auto outcome = [&](const char* o) { return a.outcomes.count(o) ? a.outcomes.at(o) : 0L; };
    items += fmt::format(
        "{}\n    {{\"agent\": {}, \"rate\": {:.6f}, \"seed_ci95\": {}, \"seed_rates\": {}, \"successes\": {}, "
        "\"trials\": {}, \"wilson95\": [{:.6f}, {:.6f}], \"collided\": {}, \"timeouts\": {}, \"invalid\": {}, "
        "\"paper\": {}}}",
        i ? "," : "", JsonString(a.name), a.mean.mean, RateCi(a.mean), List(a.rates, [](double v) { return Num(v); }),
        a.successes, a.trials, w.lo, w.hi, outcome("collided"), outcome("timeout"), outcome("invalid"),
        a.paper ? fmt::format("{{\"successes\": {}, \"trials\": {}}}", a.paper->successes, a.paper->trials)
                : std::string("null"));
  }
  return items;
}

// The declared contrasts across seeds, as AgentItems.
std::string ContrastItems(const Summary& s) {
  std::string items;
  for (std::size_t i = 0; i < s.contrasts.size(); ++i) {
    const auto& c = s.contrasts[i];
    items += fmt::format(
        "{}\n    {{\"a\": {}, \"b\": {}, \"question\": {}, \"mean_difference\": {}, \"ci95\": {}, \"p\": {}, "
        "\"holm_p\": {}, \"holm_family\": {}, \"equivalence_margin\": {}, \"tost_p\": {}, \"tost_holm_p\": {}, "
        "\"seeds_a_better\": {}, \"differences\": {}, \"a_used\": {}, \"b_used\": {}, "
        "\"leave_one_seed_out\": {}, \"descriptive_only\": {}}}",
        i ? "," : "", JsonString(c.a), JsonString(c.b), JsonString(c.question), Num(c.mean.mean), Ci(c.mean),
        Num(c.mean.p), Num(c.holm_p),
        JsonString(fmt::format("the {} declared contrasts of this run", s.contrasts.size())), Num(c.margin),
        Num(c.tost_p), Num(c.tost_holm_p), c.seeds_a_better, List(c.differences, [](double v) { return Num(v); }),
        Names(c.a_used), Names(c.b_used), c.leave_one_out ? "true" : "false", c.descriptive_only ? "true" : "false");
  }
  return items;
}

// Learning seed 0's paired comparisons, as AgentItems.
std::string ComparisonItems(const Summary& s) {
  std::string items;

  const auto& cmp = s.seeds.empty() ? std::vector<Comparison>{} : s.seeds[0].comparisons;
  for (std::size_t i = 0; i < cmp.size(); ++i) {
    const auto& c = cmp[i];
    items += fmt::format(
        "{}\n    {{\"a\": {}, \"b\": {}, \"difference\": {:.6f}, \"newcombe95\": [{:.6f}, {:.6f}], "
        "\"fisher_p\": {:.6g}, \"mcnemar_p\": {:.6g}, \"barnard_p\": {}, \"pairs\": {{\"both\": {}, \"a_only\": {}, "
        "\"b_only\": {}, \"neither\": {}}}, "
        "\"descriptive_only\": {}}}",
        i ? "," : "", JsonString(c.a), JsonString(c.b), c.difference, c.interval.lo, c.interval.hi, c.fisher_p,
        c.mcnemar_p, c.barnard_p ? Num(*c.barnard_p) : std::string("null"), c.pairs.both, c.pairs.a_only,
        c.pairs.b_only, c.pairs.neither, c.descriptive_only ? "true" : "false");
  }
  return items;
}

// The gate diagnostics across seeds, as AgentItems.
std::string DiagnosticItems(const Summary& s) {
  std::string items;

  for (std::size_t i = 0; i < s.diagnostics.size(); ++i) {
    const auto& d = s.diagnostics[i];
    items += fmt::format(
        "{}\n    {{\"agent\": {}, \"accuracy\": {}, \"accuracy_ci95\": {}, \"seed_accuracy\": {}, "
        "\"switches\": {}, \"censored\": {}, \"median_latency_steps\": {}, \"identified_within_30\": {}, "
        "\"mean_entropy_nats\": {}, \"disagreement\": {}, \"costly\": {}, \"confusion\": {}, \"pinned_share\": {}}}",
        i ? "," : "", JsonString(d.name), Num(d.mean_accuracy.mean), RateCi(d.mean_accuracy),
        List(d.accuracy, [](double v) { return Num(v); }), d.switches, d.censored,
        d.median_latency < 0 ? std::string("null") : std::to_string(d.median_latency), Num(d.identified_within_30),
        d.mean_entropy < 0 ? std::string("null") : Num(d.mean_entropy), Num(d.disagreement), Num(d.costly),
        Matrix(d.confusion), List(d.pinned_share, [](double v) { return Num(v); }));
  }
  return items;
}

// The units run with an adaptive budget: where each stopped ("]" alone without any).
std::string StopItems(const RunRecord& r) {
  std::string items;
  bool first = true;
  for (const auto& seed : r.learn_seeds) {
    for (const auto& a : seed.agents) {
      if (!a.stop) continue;
      const StopRecord& st = *a.stop;
      items += fmt::format(
          "{}\n    {{\"agent\": {}, \"learn_seed\": {}, \"baseline\": {}, \"alpha\": {}, \"block\": {}, "
          "\"trials\": {}, \"e_value\": {}, \"agent_wins\": {}, \"baseline_wins\": {}, \"decided\": {}}}",
          first ? "" : ",", JsonString(a.name), seed.index, JsonString(st.baseline), Num(st.alpha), st.block, st.trials,
          Num(st.e_value), st.agent_wins, st.baseline_wins, st.decided ? "true" : "false");
      first = false;
    }
  }
  items += first ? "]" : "\n  ]";
  return items;
}

}  // namespace

std::string SummaryJson(const RunRecord& r, const Summary& s) {
  std::string out = "{\n";
  out += fmt::format("  \"name\": {},\n  \"config\": {},\n  \"config_hash\": \"{:016x}\",\n  \"seed\": {},\n",
                     JsonString(r.name), JsonString(r.config_path), r.config_hash, r.seed);
  out += fmt::format(
      "  \"revision\": {},\n  \"threads\": {},\n  \"ranks\": {},\n  \"learn_seeds\": {},\n  \"trials_per_agent\": "
      "{},\n",
      JsonString(r.revision), r.threads, r.ranks, s.learn_seeds, s.trials_per_seed);
  out += "  \"explored_transitions\": " +
         List(r.learn_seeds, [](const LearnSeedRecord& k) { return std::to_string(k.explored_transitions); }) + ",\n";
  out += fmt::format("  \"field\": {{\"width\": {}, \"length\": {}}},\n  \"control_period\": {},\n", r.field_width,
                     r.field_length, r.control_period);
  out += "  \"behaviours\": " + Names(r.behaviours) + ",\n  \"modules\": " + Names(r.modules) + ",\n";
  out += "  \"module_of_behaviour\": " + List(r.module_of_behaviour, [](int m) { return std::to_string(m); }) + ",\n";
  out += fmt::format(
      "  \"timings_seconds\": {{\"explore\": {:.3f}, \"plan\": {:.3f}, \"evaluate\": {:.3f}, \"total\": {:.3f}}},\n",
      r.explore_seconds, r.plan_seconds, r.eval_seconds, r.total_seconds);
  out += "  \"planning_seed0\": [";
  const auto& plans = r.learn_seeds.empty() ? std::vector<PlanRecord>{} : r.learn_seeds[0].plans;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    out += i ? ",\n    " : "\n    ";
    out += ToJson(plans[i]);
  }
  out += "\n  ],\n  \"agents\": [";
  out += AgentItems(s);
  out += "\n  ],\n  \"contrasts\": [";
  out += ContrastItems(s);
  out += "\n  ],\n  \"comparisons_seed0\": [";
  out += ComparisonItems(s);
  out += "\n  ],\n  \"diagnostics\": [";
  out += DiagnosticItems(s);
  out += "\n  ],\n  \"cross_logloss_nats\": " + List(s.cross_logloss, [](const std::vector<double>& row) {
           return List(row, [](double v) { return Num(v); });
         });
  out += ",\n  \"self_assignment\": " + SelfAssignmentJson(r, s);
  out += ",\n  \"adaptive_stops\": [";  // units run with an adaptive budget (empty without)
  out += StopItems(r);
  out += fmt::format(",\n  \"figure_agent\": {},\n  \"figure_trial\": {}\n}}\n", JsonString(r.figure_agent),
                     r.figure_trial);
  return out;
}

}  // namespace mmrl::reports
