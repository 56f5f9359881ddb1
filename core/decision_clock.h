// When an agent chooses a new action: the decision rule shared by exploration and every learned
// agent, so the models are fitted on the same kind of held actions the agents then execute.
//   every k steps:        a new action at steps 0, k, 2k, ... (k = 1: every step, the paper's);
//   at state changes:     a new action when the observed state (ball cell, heading sector,
//                         opponent cell) differs from the one the held action was chosen in, or
//                         after `cap` steps of holding (Asada et al., Machine Learning 23, 1996:
//                         one action is a primitive repeated until the state changes; the cap
//                         keeps a robot that stands still from holding forever).
#pragma once

#include "core/agent.h"

namespace mmrl::core {

/// The rule: with max_hold > 0, decide at state changes (at most max_hold steps apart), else
/// every `every` steps.
struct DecisionRule {
  int every = 1;     ///< >= 1; used when max_hold == 0
  int max_hold = 0;  ///< > 0: decide at state changes, at most this many steps apart; 0: off

  bool AtChanges() const { return max_hold > 0; }
};

/// Per-episode state of a DecisionRule. Call Decide() once per control step, in order.
class DecisionClock {
 public:
  explicit DecisionClock(DecisionRule rule = {}) : rule_(rule) {}
  /// Starts a new episode (the next Decide() is a decision).
  void Reset() {
    step_ = 0;
    held_ = 0;
  }
  /// True when the agent chooses anew at this step, observing `obs`.
  bool Decide(const Observation& obs) {
    bool decide;
    if (rule_.AtChanges()) {
      decide = step_ == 0 || held_ >= rule_.max_hold || obs.ball_cell != ball_ || obs.opp_cell != opp_ ||
               obs.heading != heading_;
    } else {
      decide = step_ % rule_.every == 0;
    }
    ++step_;
    if (decide) {
      ball_ = obs.ball_cell;
      opp_ = obs.opp_cell;
      heading_ = obs.heading;
      held_ = 0;
    }
    ++held_;
    return decide;
  }
  /// Steps the current decision has been held, this one included (1 right after a decision).
  int Held() const { return held_; }
  const DecisionRule& Rule() const { return rule_; }

 private:
  DecisionRule rule_;
  int step_ = 0, held_ = 0;
  int ball_ = 0, opp_ = 0, heading_ = 0;
};

}  // namespace mmrl::core
