// The sticky HMM over modules that self module assignment (core/self_assignment.h) fits: each
// episode's opponent transitions come from a hidden module that switches with hazard h per
// transition, landing on any other module alike, and module m emits the next cell y with its
// categorical law P_m(y | x, a). Here: the laws as log tables, their two estimates, the most
// probable path (Viterbi) and the likelihood summed over every path (the forward algorithm).
#pragma once

#include <cstdint>
#include <vector>

#include "core/experience.h"
#include "core/transition_stream.h"

namespace mmrl::core {

/// The shape every law table of the rule has: (x, a, y) flattened as TransitionCounts does.
struct LawShape {
  int contexts = 0, actions = 0, cells = 0;
  std::size_t Row(int x, int a) const { return (static_cast<std::size_t>(x) * actions + a) * cells; }
  std::size_t Size() const { return static_cast<std::size_t>(contexts) * actions * cells; }
  std::size_t Entry(const OpponentStep& s) const { return Row(s.x, s.a) + static_cast<std::size_t>(s.y); }
};

/// log P_m(y | x, a) of one module per table entry.
using LogLaw = std::vector<double>;

/// Each module's own estimate, the models': (n + prior / cells) / (n(x, a) + prior).
std::vector<LogLaw> LogLaws(const std::vector<TransitionCounts>& counts, const LawShape& shape, double prior);

/// Each module's rows centred on the pooled law q (the sum of every module's counts, estimated
/// as above) with the weight of `concentration` observations: (n_m + c q) / (n_m(x, a) + c). A
/// row a module never visited is the pooled row, so a module pays nothing where it has no data.
std::vector<LogLaw> CentredLogLaws(const std::vector<TransitionCounts>& counts, const LawShape& shape, double prior,
                                   double concentration);

/// The laws interleaved by module: out[entry * K + m] = laws[m][entry].
std::vector<double> Interleave(const std::vector<LogLaw>& laws);

/// The most probable module sequence of one episode of T steps under the interleaved laws
/// (`table[where[t] * K + m]` is module m's log-probability of step t) and the switching prior
/// (log(1 - h) per stay, log(h / (K - 1)) per switch); ties go to the lowest index. The vectors
/// are scratch space.
void Viterbi(std::size_t T, const std::uint32_t* where, const double* table, int K, double log_stay, double log_switch,
             std::int8_t* label, std::vector<double>& delta, std::vector<double>& next, std::vector<std::int8_t>& back);

/// log p(y_1..T of every episode | laws, h): the sticky HMM's likelihood summed over every module
/// path (the forward algorithm), each episode starting in any module alike. With identical laws
/// it is that law's likelihood, whatever K: splitting pays no prior. Throws std::invalid_argument
/// for laws of another shape or a step outside it.
double ForwardLogLikelihood(const TransitionStream& stream, const std::vector<LogLaw>& laws, const LawShape& shape,
                            double hazard);

/// The episodes of `stream` with index e % every == every - 1 (`held` true) or all the others;
/// std::invalid_argument for every < 1.
TransitionStream EveryNthEpisode(const TransitionStream& stream, int every, bool held);

}  // namespace mmrl::core
