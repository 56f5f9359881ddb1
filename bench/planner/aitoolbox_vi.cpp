// AI-Toolbox's value iteration (its MDP::SparseModel and MDP::ValueIteration: Eigen's row-major
// sparse x vector product per action) on a benchmark MDP folder, as a measured peer of `mmrl plan`
// in the planner benchmark. Built only when CMake is given a copy of AI-Toolbox's source
// (-DMMRL_AITOOLBOX_DIR=..., which scripts/planner_bench.sh --aitoolbox sets); that source never
// enters this repository. Prints one JSON object, the keys of `mmrl plan --json` it can fill.
//
// The model is the folder's explicit form with our terminal semantics made explicit for a solver
// that knows no terminal mask (gen_mdp.py's rule): a terminal state's row becomes a self-loop with
// reward 0 in every action, so its value stays 0. AI-Toolbox stops when max |V_k - V_(k-1)| is not
// above the tolerance, but treats any tolerance within 1e-6 of 0 as 0 and then runs the whole
// horizon (checkDifferentSmall), so a tolerance of exactly 1e-6 (the benchmark's) is given as the
// next double above it, and one below 1e-6 is refused: AI-Toolbox cannot stop there. The stopping
// rule is then ours (our residual is the same max |V_k - V_(k-1)|).
#include <fmt/format.h>
#include <AIToolbox/MDP/Algorithms/ValueIteration.hpp>
#include <AIToolbox/MDP/SparseModel.hpp>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/planner/mdp_files.h"

namespace {

struct Args {
  std::string mdp, save_v;
  double gamma = 0.95, tolerance = 1e-6;
  unsigned horizon = 100000;
};

constexpr const char* kUsage =
    "usage: mmrl_aitoolbox_vi --mdp DIR [--gamma G (0.95)] [--tolerance T (1e-6)] [--horizon H (100000)] [--save-v "
    "FILE]\n"
    "AI-Toolbox's sparse value iteration on a benchmark MDP folder (a peer for `mmrl plan`); prints one JSON line.\n";

// A number in [lo, hi] from `text`, or a message naming the option.
template <class T>
T Number(const std::string& option, const std::string& text, T lo, T hi) {
  T v{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !(v >= lo && v <= hi)) {
    throw std::invalid_argument(fmt::format("{}: expected a number in [{}, {}], got '{}'", option, lo, hi, text));
  }
  return v;
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "-h" || flag == "--help") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= argc) throw std::invalid_argument(flag + ": expected a value after it (" + kUsage + ")");
    const std::string value = argv[++i];
    if (flag == "--mdp")
      a.mdp = value;
    else if (flag == "--save-v")
      a.save_v = value;
    else if (flag == "--gamma")
      a.gamma = Number(flag, value, 0.0, 0.999999999);
    else if (flag == "--tolerance")
      a.tolerance = Number(flag + " (AI-Toolbox reads one below 1e-6 as none)", value, 1e-6, 1.0);
    else if (flag == "--horizon")
      a.horizon = Number(flag, value, 1u, 100000000u);
    else
      throw std::invalid_argument("unknown option '" + flag + "'\n" + kUsage);
  }
  if (a.mdp.empty()) throw std::invalid_argument(std::string("--mdp is required\n") + kUsage);
  return a;
}

double Ms(std::chrono::steady_clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

AIToolbox::MDP::SparseModel ToModel(const mmrl::solver::SparseMdp& m, double gamma) {
  const int S = m.States(), A = m.Actions();
  AIToolbox::SparseMatrix3D t;
  for (int a = 0; a < A; ++a) {
    const mmrl::solver::SparseRows& p = m.P[static_cast<std::size_t>(a)];
    AIToolbox::SparseMatrix2D pa(S, S);
    pa.reserve(p.NonZeros());
    for (int s = 0; s < S; ++s) {
      pa.startVec(s);
      if (m.terminal[static_cast<std::size_t>(s)]) {
        pa.insertBack(s, s) = 1.0;
        continue;
      }
      for (int k = p.RowPtr()[s]; k < p.RowPtr()[s + 1]; ++k) pa.insertBack(s, p.Col()[k]) = p.Val()[k];
    }
    pa.finalize();
    t.push_back(std::move(pa));
  }
  AIToolbox::SparseMatrix2D r(S, A);
  std::vector<Eigen::Triplet<double>> entries;
  for (int s = 0; s < S; ++s) {
    if (m.terminal[static_cast<std::size_t>(s)]) continue;
    for (int a = 0; a < A; ++a) {
      if (m.R(s, a) != 0.0) entries.emplace_back(s, a, m.R(s, a));
    }
  }
  r.setFromTriplets(entries.begin(), entries.end());
  return AIToolbox::MDP::SparseModel(AIToolbox::NO_CHECK, static_cast<std::size_t>(S), static_cast<std::size_t>(A),
                                     std::move(t), std::move(r), gamma);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args args = Parse(argc, argv);
    const auto t0 = std::chrono::steady_clock::now();
    const AIToolbox::MDP::SparseModel model = ToModel(mmrl::bench::ReadExplicitMdp(args.mdp), args.gamma);
    const auto t1 = std::chrono::steady_clock::now();
    // The pitfall above: 1e-6 itself would mean "no tolerance" (smaller ones are refused by Parse).
    const double tolerance = args.tolerance <= 1e-6 ? std::nextafter(1e-6, 1.0) : args.tolerance;
    AIToolbox::MDP::ValueIteration vi(args.horizon, tolerance);
    const auto [variation, vf, q] = vi(model);
    const auto t2 = std::chrono::steady_clock::now();
    // Sweeps: AI-Toolbox does not report them. Off the clock, the same sweeps again one at a time
    // (a horizon of 1 from the previous values: the same operations, so the same sequence) until
    // the variation that stopped the solve is reached.
    long sweeps = 0;
    AIToolbox::MDP::ValueFunction step;
    for (double change = 2.0 * tolerance + 1.0; sweeps < args.horizon && change > tolerance; ++sweeps) {
      AIToolbox::MDP::ValueIteration one(1, tolerance, step);
      auto [c, v, unused] = one(model);
      change = c;
      step = std::move(v);
    }
    if (!args.save_v.empty()) {
      std::ofstream out(args.save_v, std::ios::binary);
      out.write(reinterpret_cast<const char*>(vf.values.data()),
                static_cast<std::streamsize>(vf.values.size() * sizeof(double)));
      if (!out) throw std::runtime_error(args.save_v + ": cannot write V");
    }
    const double solve_ms = Ms(t2 - t1);
    std::cout << fmt::format(
        "{{\"solver\": \"AI-Toolbox\", \"mdp\": \"{}\", \"states\": {}, \"actions\": {}, \"gamma\": {}, \"tolerance\": "
        "{:.17g}, "
        "\"sweeps\": {}, \"converged\": {}, \"residual\": {:.6g}, \"ms_per_sweep\": {:.6g}, \"solve_ms\": {:.6g}, "
        "\"load_ms\": {:.6g}}}\n",
        args.mdp, model.getS(), model.getA(), args.gamma, tolerance, sweeps, variation <= tolerance ? "true" : "false",
        variation, sweeps > 0 ? solve_ms / static_cast<double>(sweeps) : 0.0, solve_ms, Ms(t1 - t0));
  } catch (const std::exception& e) {
    std::cerr << "aitoolbox_vi: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
