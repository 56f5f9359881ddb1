#include "core/sticky_hmm.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mmrl::core {
namespace {

// n(x, a): the counts of the row starting at `row`.
template <class Counts>
std::uint64_t RowTotal(const Counts& n, std::size_t row, int cells) {
  std::uint64_t total = 0;
  for (int y = 0; y < cells; ++y) total += n[row + y];
  return total;
}

}  // namespace

std::vector<LogLaw> LogLaws(const std::vector<TransitionCounts>& counts, const LawShape& shape, double prior) {
  std::vector<LogLaw> out(counts.size(), LogLaw(shape.Size()));
  const double spread = prior / shape.cells;
  for (std::size_t m = 0; m < counts.size(); ++m) {
    const auto& n = counts[m].Raw();
    auto& lp = out[m];
    for (std::size_t row = 0; row < shape.Size(); row += static_cast<std::size_t>(shape.cells)) {
      const std::uint64_t total = RowTotal(n, row, shape.cells);
      const double log_total = std::log(static_cast<double>(total) + prior);
      for (int y = 0; y < shape.cells; ++y) lp[row + y] = std::log(n[row + y] + spread) - log_total;
    }
  }
  return out;
}

std::vector<LogLaw> CentredLogLaws(const std::vector<TransitionCounts>& counts, const LawShape& shape, double prior,
                                   double concentration) {
  std::vector<double> pooled(shape.Size(), 0.0);  // the pooled law q, as probabilities
  {
    std::vector<std::uint64_t> n(shape.Size(), 0);
    for (const auto& c : counts) {
      for (std::size_t i = 0; i < n.size(); ++i) n[i] += c.Raw()[i];
    }
    const double spread = prior / shape.cells;
    for (std::size_t row = 0; row < shape.Size(); row += static_cast<std::size_t>(shape.cells)) {
      const std::uint64_t total = RowTotal(n, row, shape.cells);
      for (int y = 0; y < shape.cells; ++y)
        pooled[row + y] = (static_cast<double>(n[row + y]) + spread) / (static_cast<double>(total) + prior);
    }
  }
  std::vector<LogLaw> out(counts.size(), LogLaw(shape.Size()));
  for (std::size_t m = 0; m < counts.size(); ++m) {
    const auto& n = counts[m].Raw();
    auto& lp = out[m];
    for (std::size_t row = 0; row < shape.Size(); row += static_cast<std::size_t>(shape.cells)) {
      const std::uint64_t total = RowTotal(n, row, shape.cells);
      const double log_total = std::log(static_cast<double>(total) + concentration);
      for (int y = 0; y < shape.cells; ++y)
        lp[row + y] = std::log(static_cast<double>(n[row + y]) + concentration * pooled[row + y]) - log_total;
    }
  }
  return out;
}

std::vector<double> Interleave(const std::vector<LogLaw>& laws) {
  const std::size_t K = laws.size(), n = laws.empty() ? 0 : laws[0].size();
  std::vector<double> out(n * K);
  for (std::size_t m = 0; m < K; ++m) {
    for (std::size_t i = 0; i < n; ++i) out[i * K + m] = laws[m][i];
  }
  return out;
}

void Viterbi(std::size_t T, const std::uint32_t* where, const double* table, int K, double log_stay, double log_switch,
             std::int8_t* label, std::vector<double>& delta, std::vector<double>& next,
             std::vector<std::int8_t>& back) {
  if (K == 1) {
    std::fill(label, label + T, std::int8_t{0});
    return;
  }
  delta.assign(static_cast<std::size_t>(K), 0.0);
  next.assign(static_cast<std::size_t>(K), 0.0);
  back.assign(T * static_cast<std::size_t>(K), 0);
  auto emit = [&](std::size_t t, int m) { return table[static_cast<std::size_t>(where[t]) * K + m]; };
  for (int m = 0; m < K; ++m) delta[m] = emit(0, m);  // -log K at the start is common to all
  for (std::size_t t = 1; t < T; ++t) {
    int best = 0, second = -1;  // the two best predecessors (lowest index on ties)
    for (int m = 1; m < K; ++m) {
      if (delta[m] > delta[best]) {
        second = best;
        best = m;
      } else if (second < 0 || delta[m] > delta[second]) {
        second = m;
      }
    }
    std::int8_t* bp = &back[t * static_cast<std::size_t>(K)];
    for (int m = 0; m < K; ++m) {
      const int other = m == best ? second : best;
      const double stay = delta[m] + log_stay, sw = delta[other] + log_switch;
      if (stay >= sw) {
        next[m] = stay;
        bp[m] = static_cast<std::int8_t>(m);
      } else {
        next[m] = sw;
        bp[m] = static_cast<std::int8_t>(other);
      }
      next[m] += emit(t, m);
    }
    std::swap(delta, next);
  }
  int m = 0;
  for (int i = 1; i < K; ++i) {
    if (delta[i] > delta[m]) m = i;
  }
  for (std::size_t t = T; t-- > 0;) {
    label[t] = static_cast<std::int8_t>(m);
    if (t > 0) m = back[t * static_cast<std::size_t>(K) + static_cast<std::size_t>(m)];
  }
}

double ForwardLogLikelihood(const TransitionStream& stream, const std::vector<LogLaw>& laws, const LawShape& shape,
                            double hazard) {
  const int K = static_cast<int>(laws.size());
  if (K == 0) throw std::invalid_argument("ForwardLogLikelihood: no module");
  for (const auto& law : laws) {
    if (law.size() != shape.Size()) throw std::invalid_argument("ForwardLogLikelihood: a law of another shape");
  }
  const double stay = K > 1 ? 1.0 - hazard : 1.0, move = K > 1 ? hazard / (K - 1) : 0.0;
  const auto& steps = stream.AllSteps();
  std::vector<double> alpha(static_cast<std::size_t>(K)), lp(static_cast<std::size_t>(K));
  double total = 0.0;
  for (int e = 0; e < stream.Episodes(); ++e) {
    std::fill(alpha.begin(), alpha.end(), 1.0 / K);  // P(module | the episode so far), normalised
    for (std::size_t i = stream.EpisodeBegin(e); i < stream.EpisodeBegin(e + 1); ++i) {
      const std::size_t entry = shape.Entry(steps[i]);
      if (entry >= shape.Size()) throw std::invalid_argument("ForwardLogLikelihood: a step outside the laws' shape");
      double top = -INFINITY;
      for (int m = 0; m < K; ++m) top = std::max(top, lp[m] = laws[static_cast<std::size_t>(m)][entry]);
      double sum = 0.0;
      for (int m = 0; m < K; ++m) {  // predict (the switch), then weigh by the emission
        const double prior_m = stay * alpha[m] + move * (1.0 - alpha[m]);
        alpha[m] = prior_m * std::exp(lp[m] - top);
        sum += alpha[m];
      }
      total += top + std::log(sum);
      for (auto& a : alpha) a /= sum;
    }
  }
  return total;
}

TransitionStream EveryNthEpisode(const TransitionStream& stream, int every, bool held) {
  if (every < 1) throw std::invalid_argument("EveryNthEpisode: every must be >= 1");
  TransitionStream out;
  const auto& steps = stream.AllSteps();
  const auto& behaviour = stream.Behaviours();
  for (int e = 0; e < stream.Episodes(); ++e) {
    if ((e % every == every - 1) != held) continue;
    for (std::size_t i = stream.EpisodeBegin(e); i < stream.EpisodeBegin(e + 1); ++i)
      out.Add(steps[i].x, steps[i].a, steps[i].y, behaviour[i]);
    out.EndEpisode();
  }
  return out;
}

}  // namespace mmrl::core
