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
      heading_(cells.headings, actions),
      opponent_(static_cast<std::size_t>(modules.Modules()),
                TransitionCounts(cells.Contexts(), actions, cells.Count())),
      entered_(static_cast<std::size_t>(cells.Count()) * static_cast<std::size_t>(cells.Count()), 0) {}

void Experience::Add(const Observation& from, int action, const Observation& to) {
  const int K = cells_.Count();
  MMRL_VALIDATE(from.ball_cell >= 0 && from.ball_cell < K && from.opp_cell >= 0 && from.opp_cell < K);
  MMRL_VALIDATE(to.ball_cell >= 0 && to.ball_cell < K && to.opp_cell >= 0 && to.opp_cell < K);
  MMRL_VALIDATE(action >= 0 && action < ball_.Actions());
  MMRL_VALIDATE(from.heading >= 0 && from.heading < cells_.headings && to.heading >= 0 && to.heading < cells_.headings);
  ball_.Add(from.ball_cell, action, to.ball_cell);
  heading_.Add(from.heading, action, to.heading);
  opponent_[static_cast<std::size_t>(map_.ModuleOf(from.true_behaviour))].Add(ContextOf(cells_, from), action,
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
  ball_.Merge(other.ball_);
  heading_.Merge(other.heading_);
  for (int m = 0; m < Modules(); ++m) opponent_[m].Merge(other.opponent_[m]);
  for (std::size_t i = 0; i < entered_.size(); ++i) entered_[i] += other.entered_[i];
}

namespace {

constexpr char kMagic[8] = {'M', 'M', 'R', 'L', 'E', 'X', 'P', '1'};   // no heading factor
constexpr char kMagic2[8] = {'M', 'M', 'R', 'L', 'E', 'X', 'P', '2'};  // with one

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
  const bool headed = cells_.headings > 1;
  std::string out(headed ? kMagic2 : kMagic, sizeof kMagic);
  std::vector<std::uint32_t> shape = {static_cast<std::uint32_t>(cells_.Count()),
                                      static_cast<std::uint32_t>(ball_.Actions()),
                                      static_cast<std::uint32_t>(Modules())};
  if (headed) shape.push_back(static_cast<std::uint32_t>(cells_.headings));
  Put(out, shape);
  Put(out, ball_.Raw());
  if (headed) Put(out, heading_.Raw());
  for (const auto& m : opponent_) Put(out, m.Raw());
  Put(out, entered_);
  return out;
}

Experience Experience::Deserialize(const std::string& bytes, const CellLayout& cells, int actions,
                                   const ModuleMap& modules) {
  Experience e(cells, actions, modules);
  const bool headed = cells.headings > 1;
  const char* magic = headed ? kMagic2 : kMagic;
  if (bytes.size() < sizeof kMagic || bytes.compare(0, sizeof kMagic, magic, sizeof kMagic) != 0) {
    throw std::invalid_argument(headed ? "Experience::Deserialize: not serialised experience with a heading factor"
                                       : "Experience::Deserialize: not serialised experience without a heading factor");
  }
  std::size_t at = sizeof kMagic;
  std::vector<std::uint32_t> shape(headed ? 4 : 3);
  Take(bytes, at, shape);
  if (shape[0] != static_cast<std::uint32_t>(cells.Count()) || shape[1] != static_cast<std::uint32_t>(actions) ||
      shape[2] != static_cast<std::uint32_t>(modules.Modules()) ||
      (headed && shape[3] != static_cast<std::uint32_t>(cells.headings))) {
    throw std::invalid_argument(
        "Experience::Deserialize: the bytes hold another shape (cells, actions, modules, headings)");
  }
  Take(bytes, at, e.ball_.Raw());
  if (headed) Take(bytes, at, e.heading_.Raw());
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
