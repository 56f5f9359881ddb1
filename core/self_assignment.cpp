#include "core/self_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "core/sticky_hmm.h"

namespace mmrl::core {
namespace detail {

// Runs [begin, end) of one module's labels shorter than `min_segment` go to the run before them
// (the first run of an episode to the run after it); then adjacent runs of one module join.
void MergeShortRuns(std::int8_t* label, std::size_t n, int min_segment) {
  if (min_segment <= 1 || n == 0) return;
  bool changed = true;
  while (changed) {
    changed = false;
    std::size_t begin = 0;
    while (begin < n) {
      std::size_t end = begin;
      while (end < n && label[end] == label[begin]) ++end;
      const bool whole = begin == 0 && end == n;
      if (!whole && end - begin < static_cast<std::size_t>(min_segment)) {
        const std::int8_t to = begin > 0 ? label[begin - 1] : label[end];
        std::fill(label + begin, label + end, to);
        changed = true;
        break;  // rescan from the start: the merged run may have grown its neighbour past the limit
      }
      begin = end;
    }
  }
}

}  // namespace detail

bool IsKnownAssignmentCriterion(const std::string& name) { return name == "heldout" || name == "posterior"; }
std::string KnownAssignmentCriteria() { return "heldout, posterior"; }

namespace {

constexpr double kNoScore = -std::numeric_limits<double>::infinity();

// log Gamma(x) without std::lgamma's write to the global signgam (a data race when proposals are
// scored on several threads): glibc's reentrant form, the same values.
double LogGamma(double x) {
  int sign = 0;
  return ::lgamma_r(x, &sign);
}

std::vector<TransitionCounts> Count(const TransitionStream& stream, const std::vector<std::int8_t>& label, int modules,
                                    const LawShape& shape) {
  std::vector<TransitionCounts> counts(static_cast<std::size_t>(modules),
                                       TransitionCounts(shape.contexts, shape.actions, shape.cells));
  const auto& steps = stream.AllSteps();
  for (std::size_t i = 0; i < steps.size(); ++i)
    counts[static_cast<std::size_t>(label[i])].Add(steps[i].x, steps[i].a, steps[i].y);
  return counts;
}

// The criterion a search compares assignments by, and the laws it fits: the data it learns
// from, the estimate of a module's law, and the score of a fitted assignment.
struct Rule {
  const TransitionStream& stream;    // what hard EM labels (the fitted episodes)
  const TransitionStream* heldout;   // the held-out episodes (criterion heldout), else null
  std::vector<std::uint32_t> where;  // each step of `stream`'s entry in a law table
  LawShape shape;
  double prior;
  const SelfAssignmentConfig& config;

  std::vector<LogLaw> Laws(const std::vector<TransitionCounts>& counts) const {
    return heldout ? CentredLogLaws(counts, shape, prior, config.concentration) : LogLaws(counts, shape, prior);
  }
  double Score(const std::vector<TransitionCounts>& counts, const std::vector<std::int8_t>& label) const {
    const int K = static_cast<int>(counts.size());
    return heldout ? ForwardLogLikelihood(*heldout, Laws(counts), shape, config.hazard)
                   : AssignmentScore(counts, stream, label, K, prior, config.hazard);
  }
};

// Viterbi labels of every episode of `stream` under `laws` (`where`: each step's table entry),
// short runs merged; blocks of episodes run side by side on `executor`.
std::vector<std::int8_t> Label(const TransitionStream& stream, const std::vector<std::uint32_t>& where,
                               const std::vector<LogLaw>& laws, const SelfAssignmentConfig& config,
                               const solver::Executor& executor) {
  const int K = static_cast<int>(laws.size());
  const double log_stay = K > 1 ? std::log1p(-config.hazard) : 0.0;
  const double log_switch = K > 1 ? std::log(config.hazard / (K - 1)) : kNoScore;
  const std::vector<double> table = Interleave(laws);
  std::vector<std::int8_t> label(stream.Steps());
  const int episodes = stream.Episodes();
  const int blocks = std::min(episodes, 64);
  executor.For(blocks, [&](int b) {
    std::vector<double> delta, next;
    std::vector<std::int8_t> back;
    const int first = static_cast<int>(static_cast<long>(episodes) * b / blocks);
    const int last = static_cast<int>(static_cast<long>(episodes) * (b + 1) / blocks);
    for (int e = first; e < last; ++e) {
      std::int8_t* out = label.data() + stream.EpisodeBegin(e);
      const std::size_t begin = stream.EpisodeBegin(e), T = stream.EpisodeBegin(e + 1) - begin;
      Viterbi(T, where.data() + begin, table.data(), K, log_stay, log_switch, out, delta, next, back);
      detail::MergeShortRuns(out, T, config.min_segment);
    }
  });
  return label;
}

std::vector<std::uint32_t> Entries(const TransitionStream& stream, const LawShape& shape) {
  std::vector<std::uint32_t> where;
  where.reserve(stream.Steps());
  for (const auto& st : stream.AllSteps()) where.push_back(static_cast<std::uint32_t>(shape.Entry(st)));
  return where;
}

// One proposal's hard EM: from `counts`, until no label changes.
struct Fit {
  std::vector<std::int8_t> label;
  std::vector<TransitionCounts> counts;
  double score = kNoScore;
  int iterations = 0;
};

Fit HardEm(const Rule& rule, std::vector<LogLaw> laws, const solver::Executor& executor) {
  const int K = static_cast<int>(laws.size());
  const TransitionStream& stream = rule.stream;
  std::vector<TransitionCounts> counts;
  Fit fit;
  fit.label.assign(stream.Steps(), -1);
  for (int it = 0; it < rule.config.max_iterations; ++it) {
    std::vector<std::int8_t> label =
        Label(stream, rule.where, it == 0 ? laws : rule.Laws(counts), rule.config, executor);
    ++fit.iterations;
    const bool same = label == fit.label;
    fit.label = std::move(label);
    counts = Count(stream, fit.label, K, rule.shape);
    if (same) break;
  }
  fit.counts = std::move(counts);
  for (const auto& c : fit.counts) {
    if (c.Total() < static_cast<std::uint64_t>(rule.config.min_segment))
      return fit;  // a module left (nearly) empty: no fit
  }
  fit.score = rule.Score(fit.counts, fit.label);
  return fit;
}

// A run of one module's consecutive transitions within an episode, and how badly it fits.
struct Run {
  std::size_t begin, end;
  int module;
  double surprise;  // mean -log P_module(y | x, a) over the run
};

// The `n` runs the current modules explain worst, taken in turn over the modules (each module's
// worst first), among runs of at least 2 x min_segment transitions.
std::vector<Run> WorstRuns(const Rule& rule, const Fit& fit) {
  const TransitionStream& stream = rule.stream;
  const int n = rule.config.candidates, min_segment = rule.config.min_segment;
  const int K = static_cast<int>(fit.counts.size());
  const auto lp = rule.Laws(fit.counts);
  std::vector<std::vector<Run>> by_module(static_cast<std::size_t>(K));
  const std::size_t min_length = 2 * static_cast<std::size_t>(min_segment);
  for (int e = 0; e < stream.Episodes(); ++e) {
    const std::size_t first = stream.EpisodeBegin(e), last = stream.EpisodeBegin(e + 1);
    for (std::size_t b = first; b < last;) {
      std::size_t end = b;
      double sum = 0.0;
      const int m = fit.label[b];
      for (; end < last && fit.label[end] == m; ++end) {
        sum -= lp[static_cast<std::size_t>(m)][rule.where[end]];
      }
      if (end - b >= min_length)
        by_module[static_cast<std::size_t>(m)].push_back({b, end, m, sum / static_cast<double>(end - b)});
      b = end;
    }
  }
  for (auto& runs : by_module) {
    std::stable_sort(runs.begin(), runs.end(), [](const Run& p, const Run& q) { return p.surprise > q.surprise; });
  }
  std::vector<Run> out;
  for (std::size_t rank = 0; static_cast<int>(out.size()) < n; ++rank) {
    bool any = false;
    for (const auto& runs : by_module) {
      if (rank < runs.size() && static_cast<int>(out.size()) < n) {
        out.push_back(runs[rank]);
        any = true;
      }
    }
    if (!any) break;
  }
  return out;
}

// The first laws of a proposal: the current modules', with the seed run moved out of its module,
// and a new module whose law in each (x, a) row is the seed run's counts on top of its old
// module's law with the weight of kSplitWeight observations (the new module starts as a
// sharpened copy of the module it splits: where the seed says nothing, the two agree, so the
// runs like the seed can move over without paying for the rows it did not visit).
constexpr double kSplitWeight = 2.0;

std::vector<LogLaw> SplitLaws(const Rule& rule, const std::vector<TransitionCounts>& current, const Run& run) {
  const TransitionStream& stream = rule.stream;
  const LawShape& shape = rule.shape;
  std::vector<TransitionCounts> counts = current;
  TransitionCounts seed(shape.contexts, shape.actions, shape.cells);
  const auto& steps = stream.AllSteps();
  for (std::size_t i = run.begin; i < run.end; ++i) {
    counts[static_cast<std::size_t>(run.module)]
        .Raw()[shape.Row(steps[i].x, steps[i].a) + static_cast<std::size_t>(steps[i].y)] -= 1;
    seed.Add(steps[i].x, steps[i].a, steps[i].y);
  }
  std::vector<LogLaw> laws = rule.Laws(counts);
  const LogLaw& parent = laws[static_cast<std::size_t>(run.module)];
  LogLaw fresh(shape.Size());
  const double prior = rule.prior, spread = prior / shape.cells;
  const auto& n = seed.Raw();
  for (std::size_t row = 0; row < shape.Size(); row += static_cast<std::size_t>(shape.cells)) {
    std::uint64_t total = 0;
    for (int y = 0; y < shape.cells; ++y) total += n[row + y];
    const double log_total = std::log(static_cast<double>(total) + kSplitWeight + prior);
    for (int y = 0; y < shape.cells; ++y) {
      fresh[row + y] = std::log(n[row + y] + kSplitWeight * std::exp(parent[row + y]) + spread) - log_total;
    }
  }
  laws.push_back(std::move(fresh));
  return laws;
}

// Renumbers modules in the order the stream first uses them.
void Canonical(Fit& fit) {
  const int K = static_cast<int>(fit.counts.size());
  std::vector<int> to(static_cast<std::size_t>(K), -1);
  int next = 0;
  for (const auto l : fit.label) {
    if (to[static_cast<std::size_t>(l)] < 0) to[static_cast<std::size_t>(l)] = next++;
  }
  for (auto& t : to) {
    if (t < 0) t = next++;
  }
  for (auto& l : fit.label) l = static_cast<std::int8_t>(to[static_cast<std::size_t>(l)]);
  std::vector<TransitionCounts> counts(fit.counts.size(), fit.counts[0]);
  for (int m = 0; m < K; ++m)
    counts[static_cast<std::size_t>(to[static_cast<std::size_t>(m)])] = std::move(fit.counts[m]);
  fit.counts = std::move(counts);
}

}  // namespace

double AssignmentScore(const std::vector<TransitionCounts>& counts, const TransitionStream& stream,
                       const std::vector<std::int8_t>& label, int modules, double prior, double hazard) {
  double score = 0.0;
  // Dirichlet-multinomial evidence per (module, context, action) row: symmetric prior/K per cell.
  for (const auto& c : counts) {
    const int K = c.Cells();
    const double spread = prior / K, lg_spread = LogGamma(spread), lg_prior = LogGamma(prior);
    const auto& n = c.Raw();
    for (std::size_t row = 0; row < n.size(); row += static_cast<std::size_t>(K)) {
      std::uint64_t total = 0;
      double cells = 0.0;
      for (int y = 0; y < K; ++y) {
        if (n[row + y] == 0) continue;
        total += n[row + y];
        cells += LogGamma(n[row + y] + spread) - lg_spread;
      }
      if (total > 0) score += lg_prior - LogGamma(static_cast<double>(total) + prior) + cells;
    }
  }
  if (modules > 1) {  // the switching prior
    const double log_stay = std::log1p(-hazard), log_switch = std::log(hazard / (modules - 1));
    for (int e = 0; e < stream.Episodes(); ++e) {
      const std::size_t first = stream.EpisodeBegin(e), last = stream.EpisodeBegin(e + 1);
      score -= std::log(static_cast<double>(modules));
      for (std::size_t i = first + 1; i < last; ++i) score += label[i] == label[i - 1] ? log_stay : log_switch;
    }
  }
  return score;
}

SelfAssignment AssignModules(const TransitionStream& stream, const CellLayout& cells, int actions, double prior,
                             const SelfAssignmentConfig& config, const solver::Executor& executor) {
  config.Validate();
  if (!(prior > 0.0)) throw std::invalid_argument("AssignModules: prior must be > 0");
  const LawShape shape{cells.Contexts(), actions, cells.Count()};
  if (stream.Steps() != stream.EpisodeBegin(stream.Episodes())) {
    throw std::invalid_argument("AssignModules: the stream's last episode is still open (EndEpisode it first)");
  }
  for (const auto& s : stream.AllSteps()) {
    if (s.x >= shape.contexts || s.a >= shape.actions || s.y >= shape.cells) {
      throw std::invalid_argument(
          fmt::format("AssignModules: a step (x {}, a {}, y {}) lies outside {} contexts x {} "
                      "actions x {} cells",
                      s.x, s.a, s.y, shape.contexts, shape.actions, shape.cells));
    }
  }
  // Criterion heldout: hard EM fits the other episodes, every proposal is scored on these.
  const bool heldout = config.criterion == "heldout";
  TransitionStream fitted, held;
  if (heldout) {
    fitted = EveryNthEpisode(stream, config.heldout_every, false);
    held = EveryNthEpisode(stream, config.heldout_every, true);
    if (stream.Steps() > 0 && held.Steps() == 0) {
      throw std::invalid_argument(fmt::format(
          "AssignModules: criterion heldout holds out every {}th episode, and the stream has {} episode(s): "
          "explore more episodes, lower learn.self.heldout_every, or use learn.self.criterion: posterior",
          config.heldout_every, stream.Episodes()));
    }
  }
  const Rule rule{heldout ? fitted : stream,
                  heldout ? &held : nullptr,
                  Entries(heldout ? fitted : stream, shape),
                  shape,
                  prior,
                  config};
  SelfAssignment out;
  out.criterion = config.criterion;
  out.heldout_transitions = held.Steps();
  Fit best;
  best.label.assign(rule.stream.Steps(), 0);
  best.counts = Count(rule.stream, best.label, 1, shape);
  best.score = rule.Score(best.counts, best.label);
  out.score_by_modules.push_back(best.score);
  const int limit = std::min(config.max_modules, 127);
  while (static_cast<int>(best.counts.size()) < limit && rule.stream.Steps() > 0) {
    // The proposals are independent: they run side by side, each on one thread, and the best is
    // taken in proposal order (the first of equal scores), whatever ran first.
    const std::vector<Run> seeds = WorstRuns(rule, best);
    std::vector<Fit> fits(seeds.size());
    executor.For(static_cast<int>(seeds.size()), [&](int i) {
      fits[static_cast<std::size_t>(i)] =
          HardEm(rule, SplitLaws(rule, best.counts, seeds[static_cast<std::size_t>(i)]), solver::Serial());
    });
    Fit proposal;
    for (Fit& fit : fits) {
      ++out.proposals;
      out.iterations += fit.iterations;
      if (fit.score > proposal.score) proposal = std::move(fit);
    }
    if (proposal.score == kNoScore) break;
    out.score_by_modules.push_back(proposal.score);
    if (!(proposal.score - best.score > config.creation_threshold)) break;
    best = std::move(proposal);
  }
  if (heldout) {  // the found modules' laws label every episode, the held-out ones too
    const std::vector<std::uint32_t> where = Entries(stream, shape);
    std::vector<LogLaw> laws = rule.Laws(best.counts);
    for (;;) {
      best.label = Label(stream, where, laws, config, executor);
      best.counts = Count(stream, best.label, static_cast<int>(laws.size()), shape);
      // Hard EM that stopped at max_iterations may leave a module (nearly) empty under these
      // laws: drop it and label again, so every module kept has data.
      std::vector<LogLaw> kept;
      for (std::size_t m = 0; m < laws.size(); ++m) {
        if (best.counts[m].Total() >= static_cast<std::uint64_t>(config.min_segment) || laws.size() == 1)
          kept.push_back(std::move(laws[m]));
      }
      if (kept.size() == best.counts.size()) break;
      laws = std::move(kept);
    }
  }
  Canonical(best);
  out.modules = static_cast<int>(best.counts.size());
  out.label = std::move(best.label);
  out.counts = std::move(best.counts);
  out.score = best.score;
  return out;
}

TruthGain TruthScoreGain(const TransitionStream& stream, const CellLayout& cells, int actions, double prior,
                         const SelfAssignmentConfig& config, int behaviours) {
  if (behaviours <= 1) return {};
  const double hazard = config.hazard;
  const LawShape shape{cells.Contexts(), actions, cells.Count()};
  const std::vector<std::int8_t> one(stream.Steps(), 0);
  const auto pooled = Count(stream, one, 1, shape), labelled = Count(stream, stream.Behaviours(), behaviours, shape);
  TruthGain out;
  out.evidence = AssignmentScore(labelled, TransitionStream{}, {}, behaviours, prior, hazard) -
                 AssignmentScore(pooled, TransitionStream{}, {}, 1, prior, hazard);
  out.score = AssignmentScore(labelled, stream, stream.Behaviours(), behaviours, prior, hazard) -
              AssignmentScore(pooled, stream, one, 1, prior, hazard);
  // The held-out criterion: the labels' laws fitted on the other episodes, scored on the held-out
  // ones with the paths summed (the rule's criterion) and with the labels known.
  const TransitionStream fitted = EveryNthEpisode(stream, config.heldout_every, false);
  const TransitionStream held = EveryNthEpisode(stream, config.heldout_every, true);
  out.heldout_steps = held.Steps();
  if (held.Steps() == 0) return out;
  const std::vector<std::int8_t> fitted_one(fitted.Steps(), 0);
  const auto laws =
      CentredLogLaws(Count(fitted, fitted.Behaviours(), behaviours, shape), shape, prior, config.concentration);
  const auto pool = CentredLogLaws(Count(fitted, fitted_one, 1, shape), shape, prior, config.concentration);
  out.heldout = ForwardLogLikelihood(held, laws, shape, hazard) - ForwardLogLikelihood(held, pool, shape, hazard);
  const auto& steps = held.AllSteps();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::size_t entry = shape.Entry(steps[i]);
    out.heldout_labelled += laws[static_cast<std::size_t>(held.Behaviours()[i])][entry] - pool[0][entry];
  }
  return out;
}

AssignmentQuality ScoreAssignment(const std::vector<std::int8_t>& label, int modules, const TransitionStream& stream,
                                  int behaviours) {
  const auto& truth = stream.Behaviours();
  if (label.size() != truth.size()) throw std::invalid_argument("ScoreAssignment: one label per step of the stream");
  AssignmentQuality q;
  q.modules = modules;
  q.behaviours = behaviours;
  std::vector<std::vector<std::uint64_t>> table(static_cast<std::size_t>(modules),
                                                std::vector<std::uint64_t>(static_cast<std::size_t>(behaviours), 0));
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] < 0 || label[i] >= modules || truth[i] < 0 || truth[i] >= behaviours) {
      throw std::invalid_argument("ScoreAssignment: a label or behaviour out of range");
    }
    ++table[static_cast<std::size_t>(label[i])][static_cast<std::size_t>(truth[i])];
  }
  auto pairs = [](std::uint64_t n) { return 0.5 * static_cast<double>(n) * (static_cast<double>(n) - 1.0); };
  double sum_cells = 0.0, sum_rows = 0.0, sum_cols = 0.0, majority_total = 0.0;
  std::vector<std::uint64_t> cols(static_cast<std::size_t>(behaviours), 0);
  for (int m = 0; m < modules; ++m) {
    const auto& row = table[static_cast<std::size_t>(m)];
    std::uint64_t n = 0;
    int major = 0;
    for (int b = 0; b < behaviours; ++b) {
      n += row[b];
      cols[b] += row[b];
      sum_cells += pairs(row[b]);
      if (row[b] > row[major]) major = b;
    }
    sum_rows += pairs(n);
    q.transitions.push_back(n);
    q.majority.push_back(major);
    q.purity.push_back(n > 0 ? static_cast<double>(row[major]) / static_cast<double>(n) : 0.0);
    majority_total += static_cast<double>(row[major]);
  }
  for (const auto c : cols) sum_cols += pairs(c);
  const double total = pairs(label.size());
  q.purity_overall = label.empty() ? 0.0 : majority_total / static_cast<double>(label.size());
  const double expected = total > 0 ? sum_rows * sum_cols / total : 0.0, top = 0.5 * (sum_rows + sum_cols);
  // One cluster on both sides: agreement is perfect; one cluster against several: exactly 0 (the
  // formula's terms cancel there only up to rounding, and its products pass 2^53 for large n).
  const auto clusters = [](const std::vector<std::uint64_t>& sizes) {
    return std::count_if(sizes.begin(), sizes.end(), [](std::uint64_t n) { return n > 0; });
  };
  const auto modules_used = clusters(q.transitions), behaviours_used = clusters(cols);
  if (modules_used <= 1 && behaviours_used <= 1)
    q.ari = 1.0;
  else if (modules_used <= 1 || behaviours_used <= 1)
    q.ari = 0.0;
  else if (top == expected)
    q.ari = 1.0;  // every transition alone on both sides
  else
    q.ari = (sum_cells - expected) / (top - expected);
  return q;
}

}  // namespace mmrl::core
