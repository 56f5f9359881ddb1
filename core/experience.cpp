#include "core/experience.h"

#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include "common/check.h"

namespace mmrl::core {

TransitionCounts::TransitionCounts(int contexts, int actions, int cells)
    : contexts_(contexts),
      cells_(cells),
      actions_(actions),
      counts_(static_cast<std::size_t>(contexts) * actions * cells, 0) {}

std::uint64_t TransitionCounts::RowTotal(int x, int a) const {
  const auto begin = counts_.begin() + static_cast<std::ptrdiff_t>(Index(x, a, 0));
  return std::accumulate(begin, begin + cells_, std::uint64_t{0});
}

std::uint64_t TransitionCounts::Total() const {
  return std::accumulate(counts_.begin(), counts_.end(), std::uint64_t{0});
}

void TransitionCounts::Merge(const TransitionCounts& other) {
  if (other.contexts_ != contexts_ || other.cells_ != cells_ || other.actions_ != actions_)
    throw std::invalid_argument("TransitionCounts: shape mismatch");
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
}

Experience::Experience(const CellLayout& cells, int actions, const ModuleMap& modules)
    : cells_(cells),
      map_(modules),
      ball_(cells.Count(), actions),
      opponent_(static_cast<std::size_t>(modules.Modules()),
                TransitionCounts(cells.Contexts(), actions, cells.Count())),
      entered_(static_cast<std::size_t>(cells.Count()) * static_cast<std::size_t>(cells.Count()), 0) {
  for (const StateFactor& f : cells.ContextFactors()) context_.emplace_back(f.levels, actions);
}

void Experience::Add(const Observation& from, int action, const Observation& to) {
  const int K = cells_.Count();
  MMRL_VALIDATE(from.ball_cell >= 0 && from.ball_cell < K && from.opp_cell >= 0 && from.opp_cell < K);
  MMRL_VALIDATE(to.ball_cell >= 0 && to.ball_cell < K && to.opp_cell >= 0 && to.opp_cell < K);
  MMRL_VALIDATE(action >= 0 && action < ball_.Actions());
  ball_.Add(from.ball_cell, action, to.ball_cell);
  const auto& factors = cells_.ContextFactors();
  int c = 0;  // the context value of `from`, made from the levels read here (CellLayout::ContextValue)
  for (std::size_t f = 0; f < factors.size(); ++f) {
    const int levels = factors[f].levels, l = factors[f].row->value(from, levels),
              l1 = factors[f].row->value(to, levels);
    MMRL_VALIDATE(l >= 0 && l < levels && l1 >= 0 && l1 < levels);
    context_[f].Add(l, action, l1);
    c = c * levels + l;
  }
  opponent_[static_cast<std::size_t>(map_.ModuleOf(from.true_behaviour))].Add(cells_.Context(c, from.opp_cell), action,
                                                                              to.opp_cell);
  ++entered_[static_cast<std::size_t>(JointState(to.ball_cell, to.opp_cell, K))];
}

Experience Experience::WithOpponents(const ModuleMap& map, std::vector<TransitionCounts> opponent) const {
  if (static_cast<int>(opponent.size()) != map.Modules())
    throw std::invalid_argument("Experience::WithOpponents: one table per module");
  for (const auto& o : opponent) {
    if (o.Contexts() != cells_.Contexts() || o.Actions() != ball_.Actions() || o.Cells() != cells_.Count()) {
      throw std::invalid_argument("Experience::WithOpponents: an opponent table of another shape");
    }
  }
  Experience out = *this;
  out.map_ = map;
  out.opponent_ = std::move(opponent);
  return out;
}

void Experience::Merge(const Experience& other) {
  if (other.map_.OfBehaviour() != map_.OfBehaviour() || other.Modules() != Modules())
    throw std::invalid_argument("Experience: module count mismatch");
  const auto& mine = cells_.ContextFactors();
  const auto& theirs = other.cells_.ContextFactors();
  bool same = mine.size() == theirs.size() && other.Modules() == Modules();
  for (std::size_t f = 0; same && f < mine.size(); ++f)
    same = mine[f].row == theirs[f].row && mine[f].levels == theirs[f].levels;
  if (!same || other.cells_.Count() != cells_.Count() || other.ball_.Actions() != ball_.Actions()) {
    throw std::invalid_argument("Experience: shape mismatch (cells, actions or context factors)");  // before any merge
  }
  ball_.Merge(other.ball_);
  for (std::size_t f = 0; f < context_.size(); ++f) context_[f].Merge(other.context_[f]);
  for (int m = 0; m < Modules(); ++m) opponent_[m].Merge(other.opponent_[m]);
  for (std::size_t i = 0; i < entered_.size(); ++i) entered_[i] += other.entered_[i];
}

namespace {

constexpr char kMagic[8] = {'M', 'M', 'R', 'L', 'E', 'X', 'P', '1'};   // no context factor
constexpr char kMagic2[8] = {'M', 'M', 'R', 'L', 'E', 'X', 'P', '2'};  // with context factors

// The header's shape words: cells, actions, modules, then each context factor's levels.
std::vector<std::uint32_t> Shape(const CellLayout& cells, int actions, int modules) {
  std::vector<std::uint32_t> shape = {static_cast<std::uint32_t>(cells.Count()), static_cast<std::uint32_t>(actions),
                                      static_cast<std::uint32_t>(modules)};
  for (const StateFactor& f : cells.ContextFactors()) shape.push_back(static_cast<std::uint32_t>(f.levels));
  return shape;
}

template <class T>
void Put(std::string& out, const std::vector<T>& v) {
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));  // little-endian on our targets
}

template <class T>
void Take(const std::string& in, std::size_t& at, std::vector<T>& v) {
  const std::size_t n = v.size() * sizeof(T);
  if (at + n > in.size()) throw std::invalid_argument("Experience::Deserialize: the bytes end early");
  std::memcpy(v.data(), in.data() + at, n);
  at += n;
}

}  // namespace

std::string Experience::Serialize() const {
  const bool factored = !context_.empty();
  std::string out(factored ? kMagic2 : kMagic, sizeof kMagic);
  Put(out, Shape(cells_, ball_.Actions(), Modules()));
  Put(out, ball_.Raw());
  for (const auto& f : context_) Put(out, f.Raw());
  for (const auto& m : opponent_) Put(out, m.Raw());
  Put(out, entered_);
  return out;
}

Experience Experience::Deserialize(const std::string& bytes, const CellLayout& cells, int actions,
                                   const ModuleMap& modules) {
  Experience e(cells, actions, modules);
  const bool factored = !e.context_.empty();
  const char* magic = factored ? kMagic2 : kMagic;
  if (bytes.size() < sizeof kMagic || bytes.compare(0, sizeof kMagic, magic, sizeof kMagic) != 0) {
    throw std::invalid_argument(factored
                                    ? "Experience::Deserialize: not serialised experience with context factors"
                                    : "Experience::Deserialize: not serialised experience without context factors");
  }
  std::size_t at = sizeof kMagic;
  const std::vector<std::uint32_t> expected = Shape(cells, actions, modules.Modules());
  std::vector<std::uint32_t> shape(expected.size());
  Take(bytes, at, shape);
  if (shape != expected) {
    throw std::invalid_argument(
        "Experience::Deserialize: the bytes hold another shape (cells, actions, modules, context factors' levels)");
  }
  Take(bytes, at, e.ball_.Raw());
  for (auto& f : e.context_) Take(bytes, at, f.Raw());
  for (auto& m : e.opponent_) Take(bytes, at, m.Raw());
  Take(bytes, at, e.entered_);
  if (at != bytes.size()) throw std::invalid_argument("Experience::Deserialize: trailing bytes");
  return e;
}

TransitionCounts Experience::PooledOpponent() const {
  TransitionCounts pooled(cells_.Contexts(), ball_.Actions(), cells_.Count());
  for (const auto& m : opponent_) pooled.Merge(m);
  return pooled;
}

}  // namespace mmrl::core
