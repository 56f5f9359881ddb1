// Gating signals (section 3.3): a gate watches each module's probability of every observed
// transition (gate.signal: the opponent's, or the joint state's) and says which module should
// act. Gate is the interface; eq. 3 is SoftmaxProductGate (the paper's, and the default); the
// likelihood, filter and hmm gates (likelihood_gate.h, filter_gate.h, hmm_gate.h) are
// alternatives; every rule is one row of core/gate_registry.cpp (docs/gates.md lists them and
// docs/extending.md says how to add one).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "core/learning_config.h"
#include "core/log_window.h"
#include "core/module_map.h"

namespace mmrl::core {

/// What a gate may know of the task beyond its settings: when the opponent's behaviour is redrawn
/// and how likely a fresh draw is to land on each module. The filter gate reads both; the hmm gate
/// reads the prior only (it is not told the period).
struct GateContext {
  int switch_steps = 0;       ///< S: the behaviour is redrawn before every step t with t % S == 0; 0 = never
  std::vector<double> prior;  ///< per module, the chance a fresh draw lands on it; empty = uniform

  /// The context of a task that draws one of `map.Behaviours()` behaviours uniformly every
  /// `switch_steps` control steps: module m's prior is the share of behaviours mapped to it.
  static GateContext UniformDraws(const ModuleMap& map, int switch_steps);
};

/// `context.prior` checked and normalised to sum 1 (uniform when empty): std::invalid_argument
/// naming `who` unless it has one finite weight >= 0 per module with a positive sum.
std::vector<double> NormalisedPrior(int modules, const GateContext& context, const char* who);

/// A gate over a fixed number of modules. One instance serves one trial at a time.
class Gate {
 public:
  virtual ~Gate() = default;
  /// Forgets the history (start of an episode).
  virtual void Reset() = 0;
  /// Adds one step's probabilities p_i (one per module, in [0, 1]).
  virtual void Observe(std::span<const double> p) = 0;
  /// Adds one held transition (decisions at state changes, core/decision_clock.h): log_p_i is
  /// module i's log-probability of the whole hold, the sum of its `frames` steps' log-probabilities.
  /// Default: Observe(exp(log_p)), one term per decision (eq. 3 over the last T decisions). Eq. 3
  /// is not scale-free: a long hold's probability is small for every module, so lambda P differs
  /// little between them and the hold weighs little; the likelihood and filter gates use log_p.
  virtual void ObserveHeld(std::span<const double> log_p, int frames);
  /// Index of the module that should act now.
  virtual int Selected() const = 0;
  /// The signals g_i normalised to sum 1 into `out` (resized; no allocation once sized).
  virtual void NormalisedInto(std::vector<double>& out) const = 0;
  /// Number of modules.
  virtual int Modules() const = 0;

  /// NormalisedInto, returned.
  std::vector<double> Normalised() const {
    std::vector<double> g;
    NormalisedInto(g);
    return g;
  }
};

/// Eq. 3: g_i = prod_{t=-T+1..0} exp(lambda p_i^t) / sum_j exp(lambda p_j^t), where p_i^t is
/// module i's probability of the transition observed at step t. The product of T softmax terms
/// underflows for long windows, so the gate keeps log g_i = sum of (lambda p_i^t - logsumexp_j
/// lambda p_j^t) over a window of the last T steps (LogWindow). The module with the largest g acts;
/// ties go to the lowest module index. Before any transition, all g are equal.
class SoftmaxProductGate final : public Gate {
 public:
  /// `modules` >= 1; config validated first (ParameterError), nothing allocated before.
  SoftmaxProductGate(int modules, const GateConfig& config);
  void Reset() override;
  void Observe(std::span<const double> p) override;
  int Selected() const override;
  void NormalisedInto(std::vector<double>& out) const override;
  int Modules() const override { return window_.Modules(); }
  /// log g_i over the current window.
  std::span<const double> LogSignals() const { return window_.Sums(); }

 private:
  GateConfig config_;
  LogWindow window_;  // per-step log-softmax terms
};

/// The gate registered as `config.kind` over `modules` modules; ParameterError("kind") if unknown,
/// std::invalid_argument if `context` does not fit the modules.
std::unique_ptr<Gate> MakeGate(int modules, const GateConfig& config, const GateContext& context = {});

}  // namespace mmrl::core
