// Gating signals (section 3.3): a gate watches each module's probability of every observed
// opponent transition and says which module should act. Gate is the interface; eq. 3 is
// SoftmaxProductGate; other rules register in core/gate_registry.cpp under their own name.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "core/learning_config.h"

namespace mmrl::core {

/// A gate over a fixed number of modules. One instance serves one trial at a time.
class Gate {
 public:
  virtual ~Gate() = default;
  /// Forgets the history (start of an episode).
  virtual void Reset() = 0;
  /// Adds one step's probabilities p_i (one per module, in [0, 1]).
  virtual void Observe(std::span<const double> p) = 0;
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
/// lambda p_j^t) over a ring buffer of the last T steps. The module with the largest g acts;
/// ties go to the lowest module index. Before any transition, all g are equal.
class SoftmaxProductGate final : public Gate {
 public:
  /// `modules` >= 1; config validated first (ParameterError), nothing allocated before.
  SoftmaxProductGate(int modules, const GateConfig& config);
  void Reset() override;
  void Observe(std::span<const double> p) override;
  int Selected() const override;
  void NormalisedInto(std::vector<double>& out) const override;
  int Modules() const override { return static_cast<int>(log_g_.size()); }
  /// log g_i over the current window.
  std::span<const double> LogSignals() const { return log_g_; }

 private:
  GateConfig config_;
  std::vector<double> history_;  // window x modules, ring buffer of per-step log-softmax terms
  std::vector<double> log_g_;
  int filled_ = 0, head_ = 0;
};

/// The gate registered as `config.kind` over `modules` modules; ParameterError("kind") if unknown.
std::unique_ptr<Gate> MakeGate(int modules, const GateConfig& config);

}  // namespace mmrl::core
