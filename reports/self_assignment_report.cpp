// Self module assignment in a run report: modules created per learning seed against the true
// number of behaviours, each module's purity and the adjusted Rand index against the true labels
// (the labels score the assignment; it never saw them). Success against the supervised agents is
// in the main table and the declared contrasts.
#include <algorithm>

#include <fmt/format.h>

#include "reports/report_parts.h"
#include "reports/summary.h"

namespace mmrl::reports {

std::optional<SelfAssignmentSummary> SummariseSelfAssignment(const RunRecord& run) {
  SelfAssignmentSummary s;
  double seconds = 0.0;
  std::vector<double> modules;
  for (const auto& seed : run.learn_seeds) {
    if (!seed.self_assignment) continue;
    const SelfAssignmentRecord& a = *seed.self_assignment;
    s.behaviours = a.behaviours;
    s.seeds.push_back(seed.index);
    s.modules.push_back(a.modules);
    modules.push_back(a.modules);
    s.purity.push_back(a.purity_overall);
    s.worst_purity.push_back(a.purity.empty() ? 0.0 : *std::min_element(a.purity.begin(), a.purity.end()));
    s.ari.push_back(a.ari);
    s.seeds_right_count += a.modules == a.behaviours;
    s.seeds_one_module += a.modules == 1;
    seconds += a.seconds;
  }
  if (s.modules.empty()) return std::nullopt;
  s.mean_modules = StudentT(modules);
  s.mean_purity = StudentT(s.purity);
  s.mean_ari = StudentT(s.ari);
  s.mean_seconds = seconds / static_cast<double>(s.modules.size());
  return s;
}

namespace {

std::string Mean(const MeanInterval& m, const char* format) {
  const std::string mean = fmt::format(fmt::runtime(format), m.mean);
  if (!m.HasInterval()) return mean;
  return mean + " [" + fmt::format(fmt::runtime(format), m.ci.lo) + ", " + fmt::format(fmt::runtime(format), m.ci.hi) +
         "]";
}

std::string Behaviour(const RunRecord& r, int b) {
  return b >= 0 && static_cast<std::size_t>(b) < r.behaviours.size() ? r.behaviours[static_cast<std::size_t>(b)]
                                                                     : std::to_string(b);
}

}  // namespace

std::string SelfAssignmentMarkdown(const RunRecord& r, const Summary& s) {
  if (!s.self_assignment) return "";
  const SelfAssignmentSummary& a = *s.self_assignment;
  // Stores written before issue 29 have no criterion: theirs was the posterior.
  std::string criterion = "posterior";
  for (const auto& seed : r.learn_seeds) {
    if (seed.self_assignment && !seed.self_assignment->criterion.empty()) criterion = seed.self_assignment->criterion;
  }
  const bool heldout = criterion == "heldout";
  std::string md =
      "## Self module assignment\n\nModules created from the unlabelled exploration stream (`learn.assignment: self`, "
      "`learn.self.*`; docs/self_assignment.md): hard EM on a sticky HMM over modules, a new module kept when it "
      "raises the criterion's score by more than the creation threshold. ";
  md += heldout ? "The criterion is `heldout`: the log-likelihood of the held-out episodes (every "
                  "`learn.self.heldout_every`th) under the modules fitted on the others, summed over every module path "
                  "by the forward algorithm, so a split pays no prior. "
                : "The criterion is `posterior`: the hard path's Dirichlet evidence plus the switching prior (every "
                  "split of K >= 2 modules pays the path's prior, about N x hazard nats). ";
  md +=
      "The true behaviours only score it here: purity is the share of a module's transitions from its majority "
      "behaviour, ARI the adjusted Rand index between modules and behaviours over every transition (0: chance, 1: the "
      "behaviours exactly). Agent `self-assignment` acts with these modules and the run's gate; its success against "
      "the supervised agents is in the table and contrasts above. The true labels' gain is the labelled assignment "
      "(every transition in its behaviour's module) over one module, on both criteria: held out, with the paths "
      "summed (the rule's criterion) and with the held-out labels known (about N x the mutual information between "
      "behaviour and transition); and the posterior score, in brackets its evidence part alone.\n\n";
  md += fmt::format(
      "Over {} learning seeds: {} modules per seed on average, {} with exactly the {} behaviours, {} with one "
      "module; purity {}, ARI {} (mean, 95% t interval across seeds); {:.2f} s per seed to assign and plan.\n\n",
      a.modules.size(), Mean(a.mean_modules, "{:.2f}"), a.seeds_right_count, a.behaviours, a.seeds_one_module,
      Mean(a.mean_purity, "{:.3f}"), Mean(a.mean_ari, "{:.3f}"), a.mean_seconds);
  md +=
      "| learning seed | modules | purity | least pure module | ARI | modules (majority behaviour: purity, "
      "transitions) | "
      "score gain per added module (nats) | the true labels' held-out gain, nats: paths summed; labels known (N) | "
      "the true labels' posterior gain: score (evidence alone), nats |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  std::size_t i = 0;
  for (const auto& seed : r.learn_seeds) {
    if (!seed.self_assignment) continue;
    const SelfAssignmentRecord& rec = *seed.self_assignment;
    std::string parts, gains;
    for (std::size_t m = 0; m < rec.purity.size(); ++m) {
      parts += fmt::format("{}{}: {:.3f}, {:.0f}", m ? "; " : "", Behaviour(r, rec.majority[m]), rec.purity[m],
                           m < rec.module_transitions.size() ? rec.module_transitions[m] : 0.0);
    }
    for (std::size_t k = 1; k < rec.score_by_modules.size(); ++k) {
      gains += fmt::format("{}{:+.1f}{}", k > 1 ? ", " : "", rec.score_by_modules[k] - rec.score_by_modules[k - 1],
                           static_cast<int>(k) + 1 > rec.modules ? " (refused)" : "");
    }
    const std::string held = rec.heldout_transitions > 0
                                 ? fmt::format("{:+.1f}; {:+.1f} ({})", rec.truth_heldout_gain,
                                               rec.truth_heldout_labelled_gain, rec.heldout_transitions)
                                 : std::string("-");
    md += fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.3f} | {} | {} | {} | {:+.1f} ({:+.1f}) |\n", seed.index,
                      rec.modules, a.purity[i], a.worst_purity[i], a.ari[i], parts, gains.empty() ? "-" : gains, held,
                      rec.truth_gain, rec.truth_evidence_gain);
    ++i;
  }
  return md +
         "\nThe `self-assignment` confusion above has a column per majority behaviour: its modules differ in "
         "number from seed to seed, so each is counted under the behaviour most of its transitions came from.\n\n";
}

std::string SelfAssignmentJson(const RunRecord& r, const Summary& s) {
  if (!s.self_assignment) return "null";
  const SelfAssignmentSummary& a = *s.self_assignment;
  // Full precision: counts are whole numbers, scores differ by a threshold of nats at -1e6.
  auto list = [](const auto& v) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i)
      out += fmt::format("{}{:.17g}", i ? ", " : "", static_cast<double>(v[i]));
    return out + "]";
  };
  auto ci = [](const MeanInterval& m) {
    return m.HasInterval() ? fmt::format("[{:.6g}, {:.6g}]", m.ci.lo, m.ci.hi) : std::string("null");
  };
  std::string seeds = "[";
  bool first = true;
  for (const auto& seed : r.learn_seeds) {
    if (!seed.self_assignment) continue;
    const SelfAssignmentRecord& rec = *seed.self_assignment;
    // The record as declared (its modules' plans left out), with the learning seed and the majority
    // behaviours by name.
    std::string majority = "[";
    for (std::size_t m = 0; m < rec.majority.size(); ++m)
      majority += (m ? ", " : "") + JsonString(Behaviour(r, rec.majority[m]));
    seeds += fmt::format("{}\n      {{\"learn_seed\": {}, \"majority_behaviours\": {}], {}", first ? "" : ",",
                         seed.index, majority, ToJson(rec, "plans").substr(1));
    first = false;
  }
  seeds += "\n    ]";
  return fmt::format(
      "{{\n    \"behaviours\": {}, \"modules\": {}, \"modules_mean\": {:.6g}, \"seeds_right_count\": {}, "
      "\"seeds_one_module\": {}, \"purity\": {:.6g}, \"purity_ci95\": {}, \"ari\": {:.6g}, \"ari_ci95\": {}, "
      "\"mean_seconds\": {:.6g},\n    \"seeds\": {}\n  }}",
      a.behaviours, list(a.modules), a.mean_modules.mean, a.seeds_right_count, a.seeds_one_module, a.mean_purity.mean,
      ci(a.mean_purity), a.mean_ari.mean, ci(a.mean_ari), a.mean_seconds, seeds);
}

}  // namespace mmrl::reports
