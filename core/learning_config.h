// Settings of the learning system: model estimation (prior, rewards) and the gate (eq. 3 and others).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/params.h"

namespace mmrl::core {

/// How experience becomes forward and reward models.
struct ModelConfig {
  /// Dirichlet pseudo-count per (cell, action) row, spread evenly over every next cell: the
  /// estimate is (n(x, a, x') + prior / K) / (n(x, a) + prior). A row never experienced is
  /// uniform; no transition has probability 0 (the gate multiplies probabilities). > 0.
  double prior = 0.5;
  double reward_catch = 1.0;       ///< reward on catching the ball
  double reward_collision = -1.0;  ///< reward on touching the opponent
  double reward_step = 0.0;        ///< reward of any other step

  /// Throws ParameterError naming the field ("prior").
  void Validate() const { CheckFields(*this); }

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("prior", s.prior, Spec("", "Dirichlet pseudo-count per (cell, action) row, spread over all next cells").Above(0));
    v("reward_catch", s.reward_catch, Spec("", "reward on catching the ball"));
    v("reward_collision", s.reward_collision, Spec("", "reward on touching the opponent"));
    v("reward_step", s.reward_step, Spec("", "reward of any other step"));
  }
};

/// True when `name` is a registered gate (core/gate_registry.cpp).
bool IsKnownGate(const std::string& name);
/// Comma-separated registered gate names.
std::string KnownGateNames();
/// The help of gate.kind: every registered gate with its one-line description.
const char* GateKindDoc();
/// Every registered gate: (name, one-line description), in registry order.
std::vector<std::pair<std::string, std::string>> RegisteredGates();

/// True for the acting rules of gated agents: "select", "qmdp".
inline bool IsGateAct(const std::string& name) { return name == "select" || name == "qmdp"; }
/// The acting rules, comma-separated.
inline std::string GateActNames() { return "select, qmdp"; }
/// True for the gate signals: "opponent", "joint".
inline bool IsGateSignal(const std::string& name) { return name == "opponent" || name == "joint"; }
/// The gate signals, comma-separated.
inline std::string GateSignalNames() { return "opponent, joint"; }

/// The gating signal: which rule (eq. 3 by default), its parameters, what it is fed and how the
/// agent acts on it. The defaults are the paper's system.
struct GateConfig {
  std::string kind = "softmax-product";  ///< registered gate; "softmax-product" is eq. 3
  double lambda = 20.0;                  ///< scaling factor, > 0 (softmax-product only)
  int window = 30;  ///< T, observed transitions (steps; holds at state changes), >= 1 (softmax-product, likelihood;
                    ///< hmm: hazard 1/T)
  /// "select": the greedy action of the selected module; "qmdp": argmax_a sum_i g_i Q_i(s, a).
  std::string act = "select";
  /// p_i fed to the gate: "opponent": P_opp,i(o'|o,a); "joint": P_ball(b'|b,a) P_opp,i(o'|o,a).
  std::string signal = "opponent";

  /// Throws ParameterError naming the field ("lambda").
  void Validate() const { CheckFields(*this); }

  template <class S, class V>
  static void Fields(S& s, V& v) {
    v("kind", s.kind, Spec("", GateKindDoc()).OneOf(IsKnownGate, KnownGateNames, "gate"));
    v("lambda", s.lambda,
      Spec("", "lambda of eq. 3: scale of the softmax over the modules' probabilities (softmax-product only)")
          .Above(0));
    v("window", s.window,
      Spec("transitions",
           "T of eq. 3: the product runs over the last T observed transitions: control steps, or holds "
           "with decisions.at_state_changes (softmax-product, likelihood); hmm: the expected dwell, "
           "its switching hazard is 1/T")
          .AtLeast(1)
          .AtMost(100000));
    v("act", s.act,
      Spec("",
           "how a gated agent acts. select: greedy on the selected module's Q; qmdp: argmax_a sum_i g_i Q_i(s,a) "
           "with the normalised gates as belief (with the filter gate this is QMDP)")
          .OneOf(IsGateAct, GateActNames, "acting rule"));
    v("signal", s.signal,
      Spec("",
           "p_i fed to the gate each step. opponent: P_opp,i(o'|o,a) of the observed opponent transition; joint: "
           "P_ball(b'|b,a) P_opp,i(o'|o,a), the paper's wording (the observed state transition). The ball factor "
           "is shared by all modules, so it changes only softmax-product")
          .OneOf(IsGateSignal, GateSignalNames, "gate signal"));
  }
};

/// How agents act on a learned system: evaluation settings (gate.*, eval.decision_steps), which
/// travel with the evaluation, not with what was learned.
struct ActingSettings {
  GateConfig gate;         ///< a gated agent's gate
  int decision_steps = 1;  ///< a new action at steps 0, k, 2k, ... and held between; >= 1
};

}  // namespace mmrl::core
