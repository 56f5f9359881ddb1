// The opponent's observed transitions in the order they happened, episode by episode: what self
// module assignment (core/self_assignment.h) learns from. Counts (experience.h) forget the order;
// assigning experience to modules from the data alone needs it, because a behaviour holds for a
// stretch of consecutive steps. Each step also keeps the behaviour in force, for the report's
// purity and adjusted Rand index only: the assignment never reads it.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace mmrl::core {

/// One opponent transition: context x (CellLayout::Context), action a, next cell y.
struct OpponentStep {
  std::int32_t x = 0;
  std::int16_t a = 0;
  std::int16_t y = 0;
};

class TransitionStream {
 public:
  /// Appends a step to the current episode; `behaviour` is the truth (for reports).
  void Add(int x, int a, int y, int behaviour);
  /// Closes the current episode (an empty one is not kept).
  void EndEpisode();
  /// Appends every episode of `other` after this stream's (its open episode is closed first).
  void Append(const TransitionStream& other);

  int Episodes() const { return static_cast<int>(starts_.size()) - 1; }
  std::size_t Steps() const { return steps_.size(); }
  /// Index of episode e's first step; EpisodeBegin(Episodes()) == Steps() once closed.
  std::size_t EpisodeBegin(int e) const { return starts_[static_cast<std::size_t>(e)]; }
  std::span<const OpponentStep> Episode(int e) const;
  const std::vector<OpponentStep>& AllSteps() const { return steps_; }
  /// The true behaviour of every step, in step order (reports only).
  const std::vector<std::int8_t>& Behaviours() const { return behaviour_; }

  /// The stream as bytes (a header with the counts, then the arrays); Deserialize reads them
  /// back, std::invalid_argument for bytes that are not a stream.
  std::string Serialize() const;
  static TransitionStream Deserialize(const std::string& bytes);

 private:
  std::vector<OpponentStep> steps_;
  std::vector<std::int8_t> behaviour_;
  std::vector<std::size_t> starts_ = {
      0};  // episode e is [starts_[e], starts_[e + 1]); the last is the open one's start
};

}  // namespace mmrl::core
