// Stored experience (section 3.1): transition counts of the ball (shared by all modules), of the
// opponent per module (the module of the behaviour in force, from the ModuleMap), of each context
// factor of the layout (core/context.h; shared, like the ball), and how often each (ball cell,
// opponent cell) pair was entered (shared). The opponent's counts are kept per context (context
// value, opponent cell): n(c, o, a, o'). Only counts are stored: reward values are applied when
// the models are fitted (forward_model.h), so changing a reward needs no new exploration. Counts
// are integers, so merging in any order gives the same model; the one-module system pools every
// module's opponent counts into one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/agent.h"
#include "core/cells.h"
#include "core/module_map.h"

namespace mmrl::core {

/// Counts n(x, a, x') for one object, dense over contexts x actions x cells (a context is a cell,
/// or for the opponent with context factors a (context value, cell) pair; for a context factor
/// its levels, contexts = cells).
class TransitionCounts {
 public:
  /// Square: contexts = cells.
  TransitionCounts(int cells, int actions) : TransitionCounts(cells, actions, cells) {}
  TransitionCounts(int contexts, int actions, int cells);
  void Add(int x, int a, int x1, std::uint32_t n = 1) { counts_[Index(x, a, x1)] += n; }
  std::uint32_t At(int x, int a, int x1) const { return counts_[Index(x, a, x1)]; }
  /// n(x, a) = sum over x'.
  std::uint64_t RowTotal(int x, int a) const;
  std::uint64_t Total() const;
  void Merge(const TransitionCounts& other);
  /// The counts in index order ((x * actions + a) * cells + x').
  const std::vector<std::uint32_t>& Raw() const { return counts_; }
  std::vector<std::uint32_t>& Raw() { return counts_; }
  int Cells() const { return cells_; }
  int Contexts() const { return contexts_; }
  int Actions() const { return actions_; }

 private:
  std::size_t Index(int x, int a, int x1) const { return (static_cast<std::size_t>(x) * actions_ + a) * cells_ + x1; }
  int contexts_, cells_, actions_;
  std::vector<std::uint32_t> counts_;
};

/// Everything explored, ready to be turned into models.
class Experience {
 public:
  /// One opponent model per module of `modules`.
  Experience(const CellLayout& cells, int actions, const ModuleMap& modules);

  /// Records one transition; the opponent part goes to the module of `from.true_behaviour`.
  void Add(const Observation& from, int action, const Observation& to);
  /// This experience with its opponent counts replaced by `opponent` (one table per module of
  /// `map`, this shape): the ball, context and entered counts are shared by every module
  /// assignment. std::invalid_argument when the shapes differ.
  Experience WithOpponents(const ModuleMap& map, std::vector<TransitionCounts> opponent) const;
  /// Adds another Experience's counts (same shape).
  void Merge(const Experience& other);

  const TransitionCounts& Ball() const { return ball_; }
  /// Counts n(l, a, l') of context factor f's levels (CellLayout::ContextFactors order).
  const TransitionCounts& Factor(int f) const { return context_[static_cast<std::size_t>(f)]; }
  const TransitionCounts& Opponent(int module) const { return opponent_[module]; }
  /// All modules' opponent counts pooled (the one-module system's experience).
  TransitionCounts PooledOpponent() const;
  int Modules() const { return static_cast<int>(opponent_.size()); }
  const ModuleMap& Map() const { return map_; }
  const CellLayout& Cells() const { return cells_; }
  /// How often joint state s' (b' * K + o') was entered.
  std::uint64_t Entered(int s1) const { return entered_[static_cast<std::size_t>(s1)]; }
  std::uint64_t Transitions() const { return ball_.Total(); }

  /// Every count as bytes (a header naming the shape, then the arrays): what a results store
  /// keeps so a resumed sweep need not explore again. Without context factors the bytes are
  /// those of the first format (MMRLEXP1); with them, MMRLEXP2 adds each factor's levels to the
  /// header and each factor's counts after the ball's (with the heading alone, the bytes of the
  /// heading format that came before context lists).
  std::string Serialize() const;
  /// The Experience of `bytes` for this shape; std::invalid_argument when they are not one
  /// (wrong header, shape or length).
  static Experience Deserialize(const std::string& bytes, const CellLayout& cells, int actions,
                                const ModuleMap& modules);

 private:
  CellLayout cells_;
  ModuleMap map_;
  TransitionCounts ball_;
  std::vector<TransitionCounts> context_;  ///< one per context factor
  std::vector<TransitionCounts> opponent_;
  std::vector<std::uint64_t> entered_;
};

}  // namespace mmrl::core
