#include "solver/held_actions.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mmrl::solver {

void HeldActions::Check(int states, int actions) const {
  if (!Active()) return;
  if (scale.rows() != states || scale.cols() != actions || self.rows() != states || self.cols() != actions) {
    throw std::invalid_argument("HeldActions: coefficients must be S x A = " + std::to_string(states) + " x " +
                                std::to_string(actions));
  }
}

void HeldActions::Apply(int s0, int s1, double gamma, const Eigen::VectorXd& V, const unsigned char* terminal,
                        Eigen::MatrixXd& Q) const {
  if (!Active()) return;
  Check(static_cast<int>(Q.rows()), static_cast<int>(Q.cols()));
  if (gamma != discount) {
    throw std::invalid_argument("HeldActions: made for discount " + std::to_string(discount) + ", swept with " +
                                std::to_string(gamma));
  }
  for (int a = 0; a < Q.cols(); ++a) {
    for (int s = s0; s < s1; ++s) {
      if (!terminal[s]) Q(s, a) = scale(s, a) * Q(s, a) + self(s, a) * V[s];
    }
  }
}

HeldActions MakeHeldActions(const Eigen::MatrixXd& stay, double discount, int cap) {
  if (cap < 1) throw std::invalid_argument("MakeHeldActions: cap must be >= 1, got " + std::to_string(cap));
  if (!(discount >= 0.0 && discount < 1.0)) {
    throw std::invalid_argument("MakeHeldActions: discount must be in [0, 1), got " + std::to_string(discount));
  }
  HeldActions h;
  h.cap = cap;
  h.discount = discount;
  h.scale.resize(stay.rows(), stay.cols());
  h.self.resize(stay.rows(), stay.cols());
  for (Eigen::Index a = 0; a < stay.cols(); ++a) {
    for (Eigen::Index s = 0; s < stay.rows(); ++s) {
      const double q = stay(s, a);
      if (!(q >= 0.0 && q <= 1.0 + 1e-12)) {
        throw std::invalid_argument("MakeHeldActions: stay probability of state " + std::to_string(s) + ", action " +
                                    std::to_string(a) + " is " + std::to_string(q) + ", expected in [0, 1]");
      }
      const double x = discount * std::min(q, 1.0);
      // G = sum_{t<cap} x^t, summed rather than (1 - x^cap)/(1 - x): exact as x -> 1, and cap is small.
      double g = 0.0, power = 1.0;
      for (int t = 0; t < cap; ++t) {
        g += power;
        power *= x;
      }
      h.scale(s, a) = g;
      h.self(s, a) = power - g * x;  // power = x^cap
    }
  }
  return h;
}

}  // namespace mmrl::solver
