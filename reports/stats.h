// Statistics for success rates, on Boost.Math distributions:
//   Wilson score interval for one proportion, and the Clopper-Pearson exact interval;
//   Fisher's exact test (two-sided, as R's fisher.test: tables no more likely than the observed);
//   McNemar's exact test on paired outcomes (binomial on the discordant pairs);
//   Newcombe's hybrid score interval (method 10, 1998) for a difference of paired proportions;
//   Student's t interval and test of a mean (the spread across learning seeds);
//   Holm's step-down and Benjamini-Hochberg step-up adjustments of many p-values;
//   the Kaplan-Meier estimate of a survival curve with right-censored times.
#pragma once

#include <span>
#include <vector>

#include "common/records.h"

namespace mmrl::reports {

// The reports read the plain result records of common/records.h (every reports header that uses
// them includes this one): their names, used here without the records:: prefix.
using records::AgentRecord;
using records::Contrast;
using records::DiagnosticsRecord;
using records::LearnSeedRecord;
using records::PlanRecord;
using records::PublishedRate;
using records::RunRecord;
using records::SelfAssignmentRecord;
using records::StopRecord;
using records::TimeToEvent;
using records::TraceRow;
using records::TrialRecord;

/// A two-sided interval.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

/// Wilson score interval of k successes in n trials at `confidence` (e.g. 0.95). n >= 1.
Interval Wilson(long k, long n, double confidence = 0.95);

/// Clopper-Pearson exact interval of k successes in n trials (as R's binom.test): the beta
/// quantiles B(alpha/2; k, n - k + 1) and B(1 - alpha/2; k + 1, n - k), with lo = 0 at k = 0 and
/// hi = 1 at k = n. Never narrower than the nominal coverage asks; n >= 1.
Interval ClopperPearson(long k, long n, double confidence = 0.95);

/// Two-sided Fisher exact p for k1/n1 against k2/n2 (unpaired 2x2 table).
double FisherExactTwoSided(long k1, long n1, long k2, long n2);

/// Paired outcomes of agents A and B on the same trials.
struct PairedCounts {
  long both = 0;    ///< A and B succeed
  long a_only = 0;  ///< A succeeds, B fails
  long b_only = 0;  ///< B succeeds, A fails
  long neither = 0;
  long N() const { return both + a_only + b_only + neither; }
};

/// Exact two-sided McNemar p: 2 * P(X <= min(b, c)), X ~ Binomial(b + c, 1/2), capped at 1.
double McNemarExact(const PairedCounts& c);

/// Newcombe's interval for p_A - p_B with paired data. N >= 1.
Interval NewcombePairedDifference(const PairedCounts& c, double confidence = 0.95);

/// Mean of n values with Student's t interval and the two-sided p of the t test of mean = 0.
struct MeanInterval {
  long n = 0;
  double mean = 0.0;
  double sd = 0.0;  ///< sample standard deviation (n - 1); 0 for n < 2
  Interval ci;      ///< [mean, mean] for n < 2 (no spread to go on)
  double p = 1.0;   ///< NaN for n < 2 and when sd is 0 with mean != 0 (no spread to test); 1 when all are 0
  bool HasInterval() const { return n >= 2; }
};

/// Student's t over `x` (n >= 1; std::invalid_argument for an empty span).
MeanInterval StudentT(std::span<const double> x, double confidence = 0.95);

/// The two one-sided t tests (TOST) of equivalence within +-margin: the p of rejecting "the mean
/// is at most -margin or at least +margin", max of the two one-sided p's (each H0 on its side).
/// p < alpha is the same as the 1 - 2 alpha t interval lying inside (-margin, +margin). NaN for
/// n < 2, margin <= 0 or no spread (every value equal: equivalence is then decided by the value
/// alone, which a test of a mean cannot).
double EquivalenceP(std::span<const double> x, double margin);

/// Holm's step-down adjusted p-values, in the order given; NaN entries are left out of the
/// family and stay NaN.
std::vector<double> Holm(std::span<const double> p);

/// Benjamini-Hochberg step-up adjusted p-values (R's p.adjust "BH", false discovery rate), in
/// the order given; NaN entries are left out of the family and stay NaN, as in Holm.
std::vector<double> BenjaminiHochberg(std::span<const double> p);

/// e-BH (Wang and Ramdas 2022) of e-values, as adjusted levels in the order given: hypothesis i is
/// rejected at FDR level alpha iff its value is <= alpha. Equal to BH applied to min(1, 1/e), but
/// valid under any dependence between the e-values (BH on p-values needs PRDS). NaN stays NaN.
std::vector<double> EBenjaminiHochberg(std::span<const double> e);

/// One step of a Kaplan-Meier curve: S(t) just after time t, and how many were at risk at t.
struct SurvivalPoint {
  int time = 0;
  double survival = 1.0;
  long at_risk = 0;
};

/// The Kaplan-Meier estimate: one point per distinct event time, ascending (censored times only
/// shrink the risk set; at ties, events count before censorings).
std::vector<SurvivalPoint> KaplanMeier(std::span<const TimeToEvent> times);

/// The smallest time with S(t) <= 1 - q (q = 0.5: the median), or -1 if the curve never gets there.
int SurvivalQuantile(const std::vector<SurvivalPoint>& curve, double q = 0.5);

/// S(t) at time t (1 before the first event).
double SurvivalAt(const std::vector<SurvivalPoint>& curve, int t);

}  // namespace mmrl::reports
