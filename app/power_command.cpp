#include "app/power_command.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "bench/config/config_error.h"
#include "reports/power.h"

namespace mmrl::app {
namespace {

// Beyond this many trials a plan is no plan: refused with the figure rather than rounded into a
// long (whose overflow once printed a negative count).
constexpr double kMostTrials = 1e12;

// Rounds a sample size up to whole trials; the slack keeps an exact 320 computed as 320.0000000001 at 320.
long Whole(double n) { return static_cast<long>(std::ceil(n - 1e-9)); }

// Exact McNemar power is O(pairs) and the search for the exact pair count O(pairs^2) at worst:
// print them while that stays instant.
constexpr long kExactPowerMaxPairs = 1000000, kExactSearchMaxPairs = 5000;

const CLI::Validator kOpenUnit(
    [](std::string& s) -> std::string {
      double v = 0;
      try {
        std::size_t used = 0;
        v = std::stod(s, &used);
        if (used != s.size()) return "expected a number in (0, 1), got '" + s + "'";
      } catch (const std::exception&) {
        return "expected a number in (0, 1), got '" + s + "'";
      }
      return v > 0.0 && v < 1.0 ? std::string() : "expected a number in (0, 1), got " + s;
    },
    "in (0, 1)", "open unit interval");

reports::PowerOptions Options(const PowerRequest& r) { return {r.power, r.alpha, !r.one_sided}; }

std::string Target(const PowerRequest& r) {
  return fmt::format("power {:g}, alpha {:g} {}", r.power, r.alpha, r.one_sided ? "one-sided" : "two-sided");
}

void CheckFeasible(double n, const PowerRequest& r, const char* unit) {
  if (n <= kMostTrials) return;
  throw bench::ConfigError(
      fmt::format("--p1 {:g} and --p2 {:g} differ by {:.3g}: telling them apart at {} needs about {:.3g} {}, "
                  "more than {:g}; no experiment can (is the difference you expect this small?)",
                  r.p1, r.p2, std::fabs(r.p2 - r.p1), Target(r), n, unit, kMostTrials));
}

std::string TwoArms(const PowerRequest& r) {
  const reports::TwoArmSize s = reports::TrialsPerArm(r.p1, r.p2, Options(r));
  CheckFeasible(s.corrected, r, "trials per arm");
  if (r.json) {
    return fmt::format(
        "{{\"design\": \"independent\", \"p1\": {:g}, \"p2\": {:g}, \"power\": {:g}, \"alpha\": {:g}, "
        "\"two_sided\": {}, \"n_normal\": {:.3f}, \"trials_per_arm\": {}, \"n_corrected\": {:.3f}, "
        "\"trials_per_arm_corrected\": {}}}\n",
        r.p1, r.p2, r.power, r.alpha, !r.one_sided, s.normal, Whole(s.normal), s.corrected, Whole(s.corrected));
  }
  return fmt::format(
      "p1 = {:g} vs p2 = {:g} (p2 - p1 = {:+g}), two independent arms, {}:\n"
      "  {:>6} trials per arm ({} in all)  normal approximation, no continuity correction (n = {:.2f}; R's "
      "power.prop.test)\n"
      "  {:>6} trials per arm ({} in all)  Fleiss's continuity correction (n = {:.2f}): plan on this for an exact "
      "test\n",
      r.p1, r.p2, r.p2 - r.p1, Target(r), Whole(s.normal), 2 * Whole(s.normal), s.normal, Whole(s.corrected),
      2 * Whole(s.corrected), s.corrected);
}

std::string Paired(const PowerRequest& r) {
  const double n = reports::PairsForMcNemar(r.p1, r.p2, r.discordant, Options(r));
  CheckFeasible(n, r, "pairs");
  const long pairs = Whole(n);
  const double p10 = (r.discordant + (r.p1 - r.p2)) / 2, p01 = (r.discordant - (r.p1 - r.p2)) / 2;
  // The exact test's power is for the two-sided test McNemarExact runs (at level alpha).
  const bool exact = !r.one_sided && pairs <= kExactPowerMaxPairs;
  const double exact_power = exact ? reports::McNemarExactPower(pairs, p10, p01, r.alpha) : std::nan("");
  const long exact_pairs =
      exact && pairs <= kExactSearchMaxPairs ? reports::PairsForExactMcNemar(r.p1, r.p2, r.discordant, Options(r)) : -1;
  if (r.json) {
    return fmt::format(
        "{{\"design\": \"paired\", \"p1\": {:g}, \"p2\": {:g}, \"discordant\": {:g}, \"p10\": {:g}, "
        "\"p01\": {:g}, \"power\": {:g}, \"alpha\": {:g}, \"two_sided\": {}, \"n_connor\": {:.3f}, "
        "\"pairs\": {}, \"exact_power\": {}, \"pairs_exact\": {}}}\n",
        r.p1, r.p2, r.discordant, p10, p01, r.power, r.alpha, !r.one_sided, n, pairs,
        exact ? fmt::format("{:.4f}", exact_power) : std::string("null"),
        exact_pairs > 0 ? std::to_string(exact_pairs) : std::string("null"));
  }
  std::string out = fmt::format(
      "p1 = {:g} vs p2 = {:g} (p2 - p1 = {:+g}), paired trials (both agents on the same seeds),\n"
      "discordant share {:g} (A alone succeeds {:g}, B alone {:g}), {}:\n"
      "  {:>6} pairs  Connor's normal approximation to McNemar's test (n = {:.2f})",
      r.p1, r.p2, r.p2 - r.p1, r.discordant, p10, p01, Target(r), pairs, n);
  if (exact) out += fmt::format("; the exact McNemar test has power {:.3f} there", exact_power);
  out += "\n";
  if (exact_pairs > 0)
    out += fmt::format("  {:>6} pairs  the fewest at which the exact McNemar test reaches power {:g}\n", exact_pairs,
                       r.power);
  return out;
}

}  // namespace

CLI::App* AddPowerCommand(CLI::App& app, PowerRequest& request) {
  auto* power =
      app.add_subcommand("power",
                         "How many trials tell two success rates apart: the trials per arm (or pairs) for the given\n"
                         "power at level alpha, before running the comparison");
  power->add_option("--p1", request.p1, "success rate expected of agent A")->required()->check(kOpenUnit);
  power->add_option("--p2", request.p2, "success rate expected of agent B (must differ from --p1)")
      ->required()
      ->check(kOpenUnit);
  power->add_option("--power", request.power, "chance of detecting the difference if it is real")
      ->capture_default_str()
      ->check(kOpenUnit);
  power->add_option("--alpha", request.alpha, "significance level (false-alarm rate when there is no difference)")
      ->capture_default_str()
      ->check(kOpenUnit);
  power->add_flag("--one-sided", request.one_sided, "a one-sided test (only B better than A, or only worse)");
  auto* paired =
      power->add_flag("--paired", request.paired, "both agents run on the same trial seeds (McNemar's test)");
  auto* discordant = power
                         ->add_option("--discordant", request.discordant,
                                      "paired: share of trials on which exactly one agent succeeds, PSI in\n"
                                      "[|p1 - p2|, min(p1 + p2, 2 - p1 - p2)] (a pilot run's a_only + b_only over N)")
                         ->check(kOpenUnit);
  paired->needs(discordant);
  discordant->needs(paired);
  power->add_flag("--json", request.json, "one JSON object (n_* unrounded, trials_per_arm / pairs rounded up)");
  power->footer(
      "Two independent arms: the normal approximation to the pooled z test (Fleiss, Levin & Paik;\n"
      "R's power.prop.test) and the same with Fleiss's continuity correction, which approximates\n"
      "what Fisher's exact test needs (Barnard's is usually more powerful: the safe side).\n"
      "Paired: Connor (1987) for McNemar's test, where only the discordant trials carry information,\n"
      "the exact McNemar test's power at that many pairs, and the fewest pairs at which it reaches\n"
      "the power asked. Example: --p1 0.5 --p2 0.61 needs 320 trials per arm (338 corrected).\n");
  power->callback([&request] {
    if (request.p1 == request.p2)
      throw CLI::ValidationError("--p2", "must differ from --p1 (no sample detects a zero difference)");
    if (request.paired) {
      const double d = std::fabs(request.p1 - request.p2),
                   most = std::min(request.p1 + request.p2, 2 - request.p1 - request.p2);
      if (request.discordant < d || request.discordant > most) {
        throw CLI::ValidationError("--discordant", fmt::format("must be in [|p1 - p2|, min(p1 + p2, 2 - p1 - p2)] = "
                                                               "[{:g}, {:g}] for these rates, got {:g}",
                                                               d, most, request.discordant));
      }
    }
  });
  return power;
}

std::string PowerReport(const PowerRequest& request) { return request.paired ? Paired(request) : TwoArms(request); }

}  // namespace mmrl::app
