#include "core/identifiability.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mmrl::core {
namespace {

// A ratio sum(values) / sum(weights) with its standard error, episodes as the clusters. Steps
// arrive in episode order, so each episode's partial sums are closed when the next one starts.
class ClusteredRatio {
 public:
  void Add(int episode, double value, double weight = 1.0) {
    if (episode != current_) Close(), current_ = episode;
    s_ += value;
    w_ += weight;
  }
  Estimate Result() {
    Close();
    Estimate e;
    e.episodes = static_cast<long>(sums_.size());
    double S = 0.0, W = 0.0;
    for (std::size_t i = 0; i < sums_.size(); ++i) S += sums_[i], W += weights_[i];
    e.steps = static_cast<long>(W);
    if (W <= 0.0) {
      e.mean = e.raw = e.se = e.se_test = std::nan("");
      return e;
    }
    e.mean = e.raw = S / W;
    const double n = static_cast<double>(sums_.size());
    if (n < 2) {
      e.se = e.se_test = std::nan("");
      return e;
    }
    double v = 0.0;
    for (std::size_t i = 0; i < sums_.size(); ++i) {
      const double r = sums_[i] - e.mean * weights_[i];
      v += r * r;
    }
    e.se = e.se_test = std::sqrt(n / (n - 1) * v) / W;
    return e;
  }

 private:
  void Close() {
    if (w_ > 0.0) sums_.push_back(s_), weights_.push_back(w_);
    s_ = w_ = 0.0;
  }
  int current_ = -1;
  double s_ = 0.0, w_ = 0.0;
  std::vector<double> sums_, weights_;
};

}  // namespace

BehaviourCounts::BehaviourCounts(int behaviours, int contexts, int actions, int outcomes)
    : behaviours_(behaviours), contexts_(contexts), actions_(actions), outcomes_(outcomes) {
  if (behaviours < 1 || contexts < 1 || actions < 1 || outcomes < 1) {
    throw std::invalid_argument("BehaviourCounts: every dimension must be >= 1");
  }
  n_.assign(static_cast<std::size_t>(behaviours) * contexts * actions * outcomes, 0);
}

BehaviourCounts BehaviourCounts::FromExperience(const Experience& experience) {
  const int K = experience.Cells().Count();
  const int H = experience.Cells().ContextLevels();
  const int A = experience.Ball().Actions();
  BehaviourCounts out(experience.Modules(), K * H, A, K);
  for (int m = 0; m < experience.Modules(); ++m) {
    const TransitionCounts& n = experience.Opponent(m);
    for (int h = 0; h < H; ++h) {
      for (int o = 0; o < K; ++o) {
        const int c = experience.Cells().Context(h, o),
                  x = o * H + h;  // the ceiling's context order: cell, then the context value
        for (int a = 0; a < A; ++a) {
          for (int y = 0; y < K; ++y) out.n_[out.Index(m, x, a, y)] = n.At(c, a, y);
        }
      }
    }
  }
  return out;
}

void BehaviourCounts::Merge(const BehaviourCounts& other) {
  if (other.behaviours_ != behaviours_ || other.contexts_ != contexts_ || other.actions_ != actions_ ||
      other.outcomes_ != outcomes_) {
    throw std::invalid_argument("BehaviourCounts::Merge: shapes differ");
  }
  for (std::size_t i = 0; i < n_.size(); ++i) n_[i] += other.n_[i];
}

std::uint64_t BehaviourCounts::Total() const {
  std::uint64_t t = 0;
  for (const std::uint32_t v : n_) t += v;
  return t;
}

namespace {

// Every estimate of `r`, in a fixed order, for the fit groups' spread.
std::vector<Estimate*> Estimates(Identifiability& r) {
  std::vector<Estimate*> out;
  for (auto& row : r.kl) {
    for (auto& e : row) out.push_back(&e);
  }
  out.push_back(&r.mutual_information);
  out.push_back(&r.accuracy);
  out.push_back(&r.accuracy_unpinned);
  for (auto& e : r.accuracy_by_age) out.push_back(&e);
  for (auto& e : r.information_by_age) out.push_back(&e);
  return out;
}

Identifiability Evaluate(const BehaviourCounts& fit, std::span<const LabelledStep> test, double prior, int period);

}  // namespace

Identifiability EstimateIdentifiability(const BehaviourCounts& fit, std::span<const LabelledStep> test, double prior,
                                        int period) {
  return Evaluate(fit, test, prior, period);
}

bool Settled(const Estimate& e) { return std::abs(e.mean - e.check) <= 2 * e.se; }  // false for NaN

bool Settled(const Identifiability& r) {
  if (r.fit_groups < 4) return false;  // too few to see the fit's bias shrink
  const auto ok = [](const Estimate& e) { return Settled(e); };
  for (std::size_t i = 0; i < r.kl.size(); ++i) {
    for (std::size_t j = 0; j < r.kl.size(); ++j) {
      if (i != j && !ok(r.kl[i][j])) return false;
    }
  }
  return ok(r.mutual_information) && ok(r.accuracy);
}

Identifiability EstimateIdentifiability(std::span<const BehaviourCounts> fit_groups, std::span<const LabelledStep> test,
                                        double prior, int period) {
  if (fit_groups.empty()) throw std::invalid_argument("EstimateIdentifiability: no fit counts");
  BehaviourCounts all = fit_groups[0];
  for (std::size_t g = 1; g < fit_groups.size(); ++g) all.Merge(fit_groups[g]);
  Identifiability out = Evaluate(all, test, prior, period);
  out.fit_groups = static_cast<int>(fit_groups.size());
  if (fit_groups.size() < 2) return out;
  std::vector<Identifiability> groups;
  for (const auto& g : fit_groups) groups.push_back(Evaluate(g, test, prior, period));
  std::vector<Identifiability> halves;  // the first and the second half of the groups, when there are 4 or more
  if (fit_groups.size() >= 4) {
    for (std::size_t h = 0; h < 2; ++h) {
      const std::size_t lo = h * fit_groups.size() / 2, hi = (h + 1) * fit_groups.size() / 2;
      BehaviourCounts half = fit_groups[lo];
      for (std::size_t g = lo + 1; g < hi; ++g) half.Merge(fit_groups[g]);
      halves.push_back(Evaluate(half, test, prior, period));
    }
  }
  const std::vector<Estimate*> target = Estimates(out);
  std::vector<std::vector<Estimate*>> of_group, of_half;
  for (auto& g : groups) of_group.push_back(Estimates(g));
  for (auto& h : halves) of_half.push_back(Estimates(h));
  const double G = static_cast<double>(groups.size());
  for (std::size_t k = 0; k < target.size(); ++k) {
    double sum = 0.0, sum2 = 0.0;
    bool finite = true;
    for (const auto& mine : of_group) {
      if (k >= mine.size() || !std::isfinite(mine[k]->mean)) {
        finite = false;
        break;
      }
      sum += mine[k]->mean;
      sum2 += mine[k]->mean * mine[k]->mean;
    }
    Estimate& e = *target[k];
    if (!finite) {
      e.se_fit = std::nan("");
    } else {
      const double var = std::max(0.0, (sum2 - sum * sum / G) / (G - 1));  // of one group's estimate
      e.se_fit = std::sqrt(var / G);  // a group holds 1/G of the fit data: the full fit's variance is var / G
      e.mean = (G * e.raw - sum / G) / (G - 1);  // the 1/N bias term removed
      if (of_half.size() == 2 && k < of_half[0].size() && k < of_half[1].size()) {
        e.check = 2 * e.raw - 0.5 * (of_half[0][k]->mean + of_half[1][k]->mean);
      }
    }
    e.se = std::hypot(e.se_test, e.se_fit);
  }
  // The extrapolation is not bounded; the quantities are: an accuracy lies in [0, 1], the
  // information held about B at most log B.
  const auto clamp = [](Estimate& e, double lo, double hi) {
    if (std::isfinite(e.mean)) e.mean = std::clamp(e.mean, lo, hi);
  };
  clamp(out.accuracy, 0.0, 1.0);
  clamp(out.accuracy_unpinned, 0.0, 1.0);
  for (auto& e : out.accuracy_by_age) clamp(e, 0.0, 1.0);
  for (auto& e : out.information_by_age) clamp(e, -INFINITY, std::log(static_cast<double>(out.behaviours)));
  return out;
}

namespace {

// The fitted laws: log P_b(y | x, a), each behaviour's posterior-mean law under the symmetric
// Dirichlet prior, and log w_b(x, a), the behaviours' shares of the fit steps in (x, a).
class LogLaws {
 public:
  LogLaws(const BehaviourCounts& fit, double prior)
      : B_(fit.Behaviours()),
        X_(fit.Contexts()),
        A_(fit.Actions()),
        Y_(fit.Outcomes()),
        logp_(static_cast<std::size_t>(B_) * X_ * A_ * Y_),
        logw_(static_cast<std::size_t>(B_) * X_ * A_) {
    std::vector<double> rows(static_cast<std::size_t>(B_), 0.0);
    for (int x = 0; x < X_; ++x) {
      for (int a = 0; a < A_; ++a) {
        double all = 0.0;
        for (int b = 0; b < B_; ++b) {
          double n = 0.0;
          for (int y = 0; y < Y_; ++y) n += fit.At(b, x, a, y);
          rows[static_cast<std::size_t>(b)] = n;
          all += n;
          for (int y = 0; y < Y_; ++y) P(b, x, a, y) = std::log((fit.At(b, x, a, y) + prior / Y_) / (n + prior));
        }
        for (int b = 0; b < B_; ++b)
          W(b, x, a) = std::log((rows[static_cast<std::size_t>(b)] + 0.5) / (all + 0.5 * B_));
      }
    }
  }
  double P(int b, int x, int a, int y) const {
    return logp_[((static_cast<std::size_t>(b) * X_ + x) * A_ + a) * Y_ + y];
  }
  double W(int b, int x, int a) const { return logw_[(static_cast<std::size_t>(b) * X_ + x) * A_ + a]; }

 private:
  double& P(int b, int x, int a, int y) { return logp_[((static_cast<std::size_t>(b) * X_ + x) * A_ + a) * Y_ + y]; }
  double& W(int b, int x, int a) { return logw_[(static_cast<std::size_t>(b) * X_ + x) * A_ + a]; }
  int B_, X_, A_, Y_;
  std::vector<double> logp_, logw_;
};

Identifiability Evaluate(const BehaviourCounts& fit, std::span<const LabelledStep> test, double prior, int period) {
  if (!(prior > 0.0)) throw std::invalid_argument("EstimateIdentifiability: prior must be > 0");
  if (period < 1) throw std::invalid_argument("EstimateIdentifiability: period must be >= 1");
  const int B = fit.Behaviours(), X = fit.Contexts(), A = fit.Actions(), Y = fit.Outcomes();
  const LogLaws laws(fit, prior);
  const auto P = [&](int b, int x, int a, int y) { return laws.P(b, x, a, y); };
  const auto W = [&](int b, int x, int a) { return laws.W(b, x, a); };

  Identifiability out;
  out.behaviours = B;
  out.fit_steps = static_cast<long>(fit.Total());
  out.test_steps = static_cast<long>(test.size());
  std::vector<std::vector<ClusteredRatio>> kl(static_cast<std::size_t>(B),
                                              std::vector<ClusteredRatio>(static_cast<std::size_t>(B)));
  ClusteredRatio mi, accuracy, accuracy_unpinned;
  std::vector<ClusteredRatio> by_age, info_by_age;
  const double log_b = std::log(static_cast<double>(B));
  std::vector<long> steps_of(static_cast<std::size_t>(B), 0), changes_of(static_cast<std::size_t>(B), 0),
      pinned_of(static_cast<std::size_t>(B), 0);
  std::vector<double> post(static_cast<std::size_t>(B), 0.0), mix(static_cast<std::size_t>(B));
  int episode = -1, draw = -1;
  long frames = 0;
  for (const LabelledStep& s : test) {
    if (s.x < 0 || s.x >= X || s.a < 0 || s.a >= A || s.y < 0 || s.y >= Y || s.behaviour < 0 || s.behaviour >= B ||
        s.age < 0 || s.frames < 1) {
      throw std::invalid_argument("EstimateIdentifiability: test step of episode " + std::to_string(s.episode) +
                                  " lies outside the fitted laws' shape");
    }
    if (s.episode < episode) {
      throw std::invalid_argument("EstimateIdentifiability: test steps out of episode order (episode " +
                                  std::to_string(s.episode) + " after " + std::to_string(episode) + ")");
    }
    // The filter's decision at this step, from the transitions of this draw so far: a new
    // episode or a new draw resets it to the uniform prior.
    if (s.episode != episode || s.draw != draw) std::fill(post.begin(), post.end(), 0.0);
    if (s.episode != episode) episode = s.episode, out.test_episodes++;
    draw = s.draw;
    const int b = s.behaviour;
    if (s.age < period) {
      const double best = *std::max_element(post.begin(), post.end());
      int tied = 0;
      double norm = 0.0;
      for (const double v : post) tied += v >= best - 1e-12, norm += std::exp(v - best);
      const double credit = post[static_cast<std::size_t>(b)] >= best - 1e-12 ? 1.0 / tied : 0.0;
      accuracy.Add(s.episode, credit * s.frames, s.frames);
      if (!s.pinned) accuracy_unpinned.Add(s.episode, credit * s.frames, s.frames);
      if (static_cast<std::size_t>(s.age) >= by_age.size()) {
        by_age.resize(static_cast<std::size_t>(s.age) + 1);
        info_by_age.resize(static_cast<std::size_t>(s.age) + 1);
      }
      by_age[static_cast<std::size_t>(s.age)].Add(s.episode, credit);
      info_by_age[static_cast<std::size_t>(s.age)].Add(
          s.episode, log_b + post[static_cast<std::size_t>(b)] - best - std::log(norm));
    }
    // What this step's transition says.
    const double own = P(b, s.x, s.a, s.y);
    double top = -INFINITY;
    for (int j = 0; j < B; ++j) {
      const double lj = P(j, s.x, s.a, s.y);
      kl[static_cast<std::size_t>(b)][static_cast<std::size_t>(j)].Add(s.episode, own - lj);
      post[static_cast<std::size_t>(j)] += lj;
      mix[static_cast<std::size_t>(j)] = W(j, s.x, s.a) + lj;
      top = std::max(top, mix[static_cast<std::size_t>(j)]);
    }
    double sum = 0.0;
    for (const double v : mix) sum += std::exp(v - top);
    mi.Add(s.episode, own - (top + std::log(sum)));
    ++steps_of[static_cast<std::size_t>(b)];
    changes_of[static_cast<std::size_t>(b)] += s.next_cell != s.cell;
    pinned_of[static_cast<std::size_t>(b)] += s.pinned;
    frames += s.frames;
  }
  out.frames_per_step = test.empty() ? 1.0 : static_cast<double>(frames) / static_cast<double>(test.size());
  out.kl.resize(static_cast<std::size_t>(B));
  for (int i = 0; i < B; ++i) {
    for (int j = 0; j < B; ++j) {
      out.kl[static_cast<std::size_t>(i)].push_back(
          kl[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].Result());
    }
  }
  out.mutual_information = mi.Result();
  out.accuracy = accuracy.Result();
  out.accuracy_unpinned = accuracy_unpinned.Result();
  for (auto& r : by_age) out.accuracy_by_age.push_back(r.Result());
  for (auto& r : info_by_age) out.information_by_age.push_back(r.Result());
  for (int i = 0; i < B; ++i) {
    const long n = steps_of[static_cast<std::size_t>(i)];
    out.behaviour_share.push_back(test.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(test.size()));
    out.change_rate.push_back(
        n > 0 ? static_cast<double>(changes_of[static_cast<std::size_t>(i)]) / static_cast<double>(n) : std::nan(""));
    out.pinned_share.push_back(
        n > 0 ? static_cast<double>(pinned_of[static_cast<std::size_t>(i)]) / static_cast<double>(n) : std::nan(""));
  }
  return out;
}

}  // namespace

Estimate ClusteredMean(std::span<const std::pair<int, double>> values) {
  ClusteredRatio r;
  for (const auto& [episode, v] : values) r.Add(episode, v);
  return r.Result();
}

double TwoCoinAccuracy(double q, int k) {
  if (!(q > 0.0 && q < 0.5) || k < 0) throw std::invalid_argument("TwoCoinAccuracy: needs 0 < q < 1/2 and k >= 0");
  double acc = 0.0;
  for (int m = 0; m <= k; ++m) {  // m draws favour the true behaviour, each with probability 1 - q
    const double logc = std::lgamma(k + 1.0) - std::lgamma(m + 1.0) - std::lgamma(k - m + 1.0);
    const double pm = std::exp(logc + m * std::log1p(-q) + (k - m) * std::log(q));
    if (2 * m > k)
      acc += pm;
    else if (2 * m == k)
      acc += 0.5 * pm;
  }
  return acc;
}

}  // namespace mmrl::core
