#include "solver/factored_mdp.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "common/check.h"
#include "solver/dense_kernel.h"
#include "solver/simd.h"
#include "solver/sweep_max.h"

namespace mmrl::solver {
namespace {

void CheckFactor(const Factor& f, int n, const char* name, int a) {
  if (f.rows() != n || f.cols() != n) {
    throw std::invalid_argument(std::string("FactoredMdp: ") + name + "[" + std::to_string(a) + "] must be " +
                                std::to_string(n) + " x " + std::to_string(n));
  }
  if constexpr (kMmrlValidation) {
    for (int r = 0; r < n; ++r) MMRL_VALIDATE(std::abs(f.row(r).sum() - 1.0) <= 1e-9);
  }
}

}  // namespace

void FactoredMdp::Densify(double min_density) {
  Pb_dense.clear();
  PoT_dense.clear();
  Pc_dense.clear();
  const double full =
      static_cast<double>(Actions()) * (static_cast<double>(nb) * nb + static_cast<double>(nc) * no * no);
  if (Actions() == 0 || (nc == 1 && static_cast<double>(NonZeros()) < min_density * full)) return;
  for (const Factor& f : Pb) Pb_dense.emplace_back(f);
  for (const Factor& f : Po) PoT_dense.emplace_back(f.transpose());
  if (nc > 1) {
    for (const Factor& f : Pc) Pc_dense.emplace_back(f);
  }
}

long FactoredMdp::NonZeros() const {
  long n = 0;
  for (const auto* factors : {&Pb, &Po, &Pc}) {
    for (const Factor& f : *factors) n += f.nonZeros();
  }
  return n;
}

double FactoredMdp::FlopsPerSweep() const {
  const double A = Actions(), S = States(), b = nb, h = nc, o = no;
  const double backup = 2.0 * S * A;
  if (!Pb_dense.empty()) {  // T = Pb W (nb x nb times nb x h o), [Pc per ball row], U_h = T_h Po_h^T
    const double context = nc > 1 ? 2.0 * b * h * h * o : 0.0;
    return A * (2.0 * b * b * h * o + context + 2.0 * b * h * o * o) + backup;
  }
  double pb = 0, po = 0;
  for (const Factor& f : Pb) pb += static_cast<double>(f.nonZeros());
  for (const Factor& f : Po) po += static_cast<double>(f.nonZeros());
  return 2.0 * (pb * o + po * b) + backup;
}

void FactoredMdp::Validate() const {
  if (nb < 1 || no < 1 || nc < 1) throw std::invalid_argument("FactoredMdp: nb, no and nc must be >= 1");
  if (Pb.empty() || Po.size() != Pb.size() * static_cast<std::size_t>(nc)) {
    throw std::invalid_argument("FactoredMdp: one Pb per action and one Po per (action, context), at least one action");
  }
  if (Pc.size() != (nc > 1 ? Pb.size() : 0)) {
    throw std::invalid_argument("FactoredMdp: one Pc per action with a context factor (nc > 1), none without");
  }
  if (nc > 1 && (Pb_dense.size() != Pb.size() || PoT_dense.size() != Po.size() || Pc_dense.size() != Pc.size())) {
    throw std::invalid_argument("FactoredMdp: a context factor needs the dense copies (call Densify())");
  }
  if (R.rows() != States() || R.cols() != Actions()) {
    throw std::invalid_argument("FactoredMdp: R must be S x A = " + std::to_string(States()) + " x " +
                                std::to_string(Actions()));
  }
  if (static_cast<int>(terminal.size()) != States())
    throw std::invalid_argument("FactoredMdp: terminal must have S flags");
  held.Check(States(), Actions());
  for (int a = 0; a < Actions(); ++a) {
    CheckFactor(Pb[a], nb, "Pb", a);
    if (!Pb[a].isCompressed()) throw std::invalid_argument("FactoredMdp: factors must be compressed");
    if (nc > 1) CheckFactor(Pc[a], nc, "Pc", a);
    for (int h = 0; h < nc; ++h) {
      CheckFactor(OpponentFactor(a, h), no, "Po", a * nc + h);
      if (!OpponentFactor(a, h).isCompressed()) throw std::invalid_argument("FactoredMdp: factors must be compressed");
    }
  }
}

namespace {

constexpr int kStatesPerBlock = 1024;

// Four doubles, added and multiplied lane by lane (GCC's vector extension: AVX2 registers in the
// AVX2 build, pairs of SSE2 registers in the baseline; never fused, -ffp-contract=off).
using Lanes = double __attribute__((vector_size(32)));
inline __attribute__((always_inline)) Lanes Load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline __attribute__((always_inline)) void Store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
inline __attribute__((always_inline)) Lanes Splat(double x) { return Lanes{x, x, x, x}; }

// For ball rows [b0, b1): T = Pb W (each row of T a weighted sum of whole rows of W), then
// U(b, o) = sum_j Po(o, j) T(b, j). Every sum starts at 0 and adds its terms in the factors'
// column order, so each number rounds as in the plain loops (tested against them); how the loops
// are arranged around that order is free:
//  - the first product keeps 16 columns of a row of T in registers while it walks the row of Pb
//    (no load and store of T per term: it was the y += p x loop, bound by memory operations);
//  - the second runs four ball rows side by side, on T transposed four rows at a time (tt), so a
//    term of Po is one broadcast, one load and two vector operations for four states (it was a
//    scalar gather with one dependent addition per term, 60% of the sweep).
// Out of line so the compiler sees no aliasing between the factor walk and the dense buffers.
inline __attribute__((always_inline)) void KroneckerRowsImpl(const Factor& pb, const Factor& po, const double* w,
                                                             double* t, double* tt, double* u, int b0, int b1, int no) {
  const int* pb_ptr = pb.outerIndexPtr();
  const int* pb_col = pb.innerIndexPtr();
  const double* pb_val = pb.valuePtr();
  for (int b = b0; b < b1; ++b) {
    double* tb = t + static_cast<std::ptrdiff_t>(b - b0) * no;
    const int k0 = pb_ptr[b], k1 = pb_ptr[b + 1];
    int o = 0;
    for (; o + 16 <= no; o += 16) {
      Lanes a0 = Splat(0.0), a1 = a0, a2 = a0, a3 = a0;
      for (int k = k0; k < k1; ++k) {
        const Lanes p = Splat(pb_val[k]);
        const double* wk = w + static_cast<std::ptrdiff_t>(pb_col[k]) * no + o;
        a0 += p * Load(wk);
        a1 += p * Load(wk + 4);
        a2 += p * Load(wk + 8);
        a3 += p * Load(wk + 12);
      }
      Store(tb + o, a0);
      Store(tb + o + 4, a1);
      Store(tb + o + 8, a2);
      Store(tb + o + 12, a3);
    }
    for (; o + 4 <= no; o += 4) {
      Lanes a0 = Splat(0.0);
      for (int k = k0; k < k1; ++k) a0 += Splat(pb_val[k]) * Load(w + static_cast<std::ptrdiff_t>(pb_col[k]) * no + o);
      Store(tb + o, a0);
    }
    for (; o < no; ++o) {
      double acc = 0.0;
      for (int k = k0; k < k1; ++k) acc += pb_val[k] * w[static_cast<std::ptrdiff_t>(pb_col[k]) * no + o];
      tb[o] = acc;
    }
  }
  const int* po_ptr = po.outerIndexPtr();
  const int* po_col = po.innerIndexPtr();
  const double* po_val = po.valuePtr();
  int b = b0;
  for (; b + 4 <= b1; b += 4) {
    const double* t4 = t + static_cast<std::ptrdiff_t>(b - b0) * no;
    for (int j = 0; j < no; ++j) {
      for (int l = 0; l < 4; ++l) tt[4 * j + l] = t4[static_cast<std::ptrdiff_t>(l) * no + j];
    }
    double* u4 = u + static_cast<std::ptrdiff_t>(b - b0) * no;
    for (int o = 0; o < no; ++o) {
      Lanes acc = Splat(0.0);
      for (int k = po_ptr[o]; k < po_ptr[o + 1]; ++k) acc += Splat(po_val[k]) * Load(tt + 4 * po_col[k]);
      for (int l = 0; l < 4; ++l) u4[static_cast<std::ptrdiff_t>(l) * no + o] = acc[l];
    }
  }
  for (; b < b1; ++b) {
    const double* tb = t + static_cast<std::ptrdiff_t>(b - b0) * no;
    double* ub = u + static_cast<std::ptrdiff_t>(b - b0) * no;
    for (int o = 0; o < no; ++o) {
      double acc = 0.0;
      for (int k = po_ptr[o]; k < po_ptr[o + 1]; ++k) acc += po_val[k] * tb[po_col[k]];
      ub[o] = acc;
    }
  }
}

// The same loops compiled for AVX2 (4 doubles per instruction, still no fused multiply-add, so
// every sum rounds as in the baseline build: the bits do not depend on which version runs).
__attribute__((target("avx2"), noinline)) void KroneckerRowsAvx2(const Factor& pb, const Factor& po, const double* w,
                                                                 double* t, double* tt, double* u, int b0, int b1,
                                                                 int no) {
  KroneckerRowsImpl(pb, po, w, t, tt, u, b0, b1, no);
}

__attribute__((noinline)) void KroneckerRowsBase(const Factor& pb, const Factor& po, const double* w, double* t,
                                                 double* tt, double* u, int b0, int b1, int no) {
  KroneckerRowsImpl(pb, po, w, t, tt, u, b0, b1, no);
}

std::atomic<bool> allow_avx2{true};

// tt: scratch of 4 no numbers.
void KroneckerRows(const Factor& pb, const Factor& po, const double* w, double* t, double* tt, double* u, int b0,
                   int b1, int no) {
  if (UsingAvx2())
    KroneckerRowsAvx2(pb, po, w, t, tt, u, b0, b1, no);
  else
    KroneckerRowsBase(pb, po, w, t, tt, u, b0, b1, no);
}

// At most kStatesPerBlock states per block, at least kMinBlocks blocks where there are ball rows
// for them, and blocks of equal size (the last at most a row short): a learned module (34 x 34
// cells) was one block of 1,020 states and one of 136, which left a second thread idle. Blocks of
// fewer ball rows make the dense products smaller and slower per state (measured on that module:
// 4 blocks cost 11% on one thread, 8 blocks 20%; 2 cost nothing), so the minimum is 2; more
// threads than that are used by planning the modules in parallel. Each state's sums run in the
// same order whatever the block's size, so the bits do not depend on it (tested at any thread
// count, and by the golden results).
constexpr int kMinBlocks = 2;
int RowsPerBlock(int nb, int no) {
  const int max_rows = std::max(1, kStatesPerBlock / std::max(1, no));
  const int blocks = std::max(kMinBlocks, (nb + max_rows - 1) / max_rows);
  return std::max(1, (nb + blocks - 1) / blocks);
}

// With a context factor a block's products are matrix-matrix only with several ball rows: one
// row makes every product a matrix-vector product that re-reads all C opponent factors (A C K^2
// numbers, megabytes) per ball row. 16 rows of 8 x 130 states keep a block's scratch ~0.4 MB.
constexpr int kStatesPerContextBlock = 16384;
int RowsPerBlock(int nb, int nc, int no) {
  return nc == 1 ? RowsPerBlock(nb, no) : std::max(1, kStatesPerContextBlock / std::max(1, nc * no));
}

}  // namespace

void AllowAvx2(bool allow) { allow_avx2.store(allow); }

bool UsingAvx2() {
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported && allow_avx2.load(std::memory_order_relaxed);
}

int FactoredMdp::SweepBlocks() const {
  const int rows = RowsPerBlock(nb, nc, no);
  return (nb + rows - 1) / rows;
}

namespace {

// The three-factor backup of ball rows [b0, b1) for action a into u ((b1 - b0) x nc no, row-major).
void ContextBlock(const FactoredMdp& m, int a, int b0, int b1, const double* v, std::vector<double>& t,
                  std::vector<double>& t2, double* u) {
  const int rows = b1 - b0, width = m.nc * m.no;
  const DenseFactor& pb = m.Pb_dense[static_cast<std::size_t>(a)];
  DenseProduct(rows, width, m.nb, pb.data() + static_cast<std::ptrdiff_t>(b0) * m.nb, m.nb, v, width, t.data(),
               width);  // over b'
  const DenseFactor& pc = m.Pc_dense[static_cast<std::size_t>(a)];
  for (int r = 0; r < rows; ++r) {  // over c', one ball row at a time
    const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(r) * width;
    DenseProduct(m.nc, m.no, m.nc, pc.data(), m.nc, t.data() + at, m.no, t2.data() + at, m.no);
  }
  for (int h = 0; h < m.nc; ++h) {  // over o', with the opponent's law seen in c
    const DenseFactor& pot = m.PoT_dense[static_cast<std::size_t>(a) * m.nc + h];
    const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(h) * m.no;
    DenseProduct(rows, m.no, m.no, t2.data() + at, width, pot.data(), m.no, u + at, width);
  }
}

}  // namespace

double FactoredMdp::SweepBlock(int block, double discount, const Eigen::VectorXd& V, Eigen::MatrixXd& Q,
                               Eigen::VectorXd& next) const {
  const int rows = RowsPerBlock(nb, nc, no);
  const int b0 = block * rows, b1 = std::min(nb, b0 + rows);
  const int s0 = b0 * nc * no, s1 = b1 * nc * no;
  if (nc > 1) {
    thread_local std::vector<double> t, t2, u;  // scratch of this task's thread
    thread_local std::vector<int> dead;
    t.resize(static_cast<std::size_t>(s1 - s0));
    t2.resize(static_cast<std::size_t>(s1 - s0));
    u.resize(static_cast<std::size_t>(s1 - s0));
    TerminalOffsets(terminal.data() + s0, s1 - s0, dead);
    for (int a = 0; a < Actions(); ++a) {
      ContextBlock(*this, a, b0, b1, V.data(), t, t2, u.data());
      BackupColumn(&Q(s0, a), &R(s0, a), u.data(), dead, s1 - s0, discount);
    }
    held.Apply(s0, s1, discount, V, terminal.data(), Q);
    return MaxOverActions(Q, V, next, s0, s1);
  }
  thread_local std::vector<double> t, tt, u;  // scratch of this task's thread
  thread_local std::vector<int> dead;
  TerminalOffsets(terminal.data() + s0, s1 - s0, dead);
  t.resize(static_cast<std::size_t>(s1 - s0));
  tt.resize(4 * static_cast<std::size_t>(no));
  u.resize(static_cast<std::size_t>(s1 - s0));
  for (int a = 0; a < Actions(); ++a) {
    if (!Pb_dense.empty()) {  // blocked dense products: U = Pb[b0:b1, :] W Po^T
      const DenseFactor& pb = Pb_dense[static_cast<std::size_t>(a)];
      DenseProduct(b1 - b0, no, nb, pb.data() + static_cast<std::ptrdiff_t>(b0) * nb, nb, V.data(), no, t.data(), no);
      DenseProduct(b1 - b0, no, no, t.data(), no, PoT_dense[static_cast<std::size_t>(a)].data(), no, u.data(), no);
    } else {
      KroneckerRows(Pb[a], Po[a], V.data(), t.data(), tt.data(), u.data(), b0, b1, no);
    }
    BackupColumn(&Q(s0, a), &R(s0, a), u.data(), dead, s1 - s0, discount);
  }
  held.Apply(s0, s1, discount, V, terminal.data(), Q);
  return MaxOverActions(Q, V, next, s0, s1);
}

Eigen::MatrixXd FactoredMdp::StayProbabilities() const {
  Eigen::MatrixXd q(States(), Actions());
  for (int a = 0; a < Actions(); ++a) {
    const Factor& pb = Pb[static_cast<std::size_t>(a)];
    for (int b = 0; b < nb; ++b) {
      for (int h = 0; h < nc; ++h) {
        const double qbh = pb.coeff(b, b) * (nc > 1 ? Pc[static_cast<std::size_t>(a)].coeff(h, h) : 1.0);
        const Factor& po = OpponentFactor(a, h);
        for (int o = 0; o < no; ++o) q((b * nc + h) * no + o, a) = qbh * po.coeff(o, o);
      }
    }
  }
  return q;
}

void KroneckerRow(const FactoredMdp& mdp, int a, int s, std::vector<std::pair<int, double>>& row) {
  if (mdp.nc > 1) {
    const int nho = mdp.nc * mdp.no;
    const int b = s / nho, h = (s / mdp.no) % mdp.nc, o = s % mdp.no;
    const Factor &pb = mdp.Pb[static_cast<std::size_t>(a)], &ph = mdp.Pc[static_cast<std::size_t>(a)];
    const Factor& po = mdp.OpponentFactor(a, h);
    for (Factor::InnerIterator ib(pb, b); ib; ++ib) {
      for (Factor::InnerIterator ih(ph, h); ih; ++ih) {
        const double p = ib.value() * ih.value();
        const int base = (static_cast<int>(ib.col()) * mdp.nc + static_cast<int>(ih.col())) * mdp.no;
        for (Factor::InnerIterator io(po, o); io; ++io)
          row.emplace_back(base + static_cast<int>(io.col()), p * io.value());
      }
    }
    return;
  }
  const int b = s / mdp.no, o = s % mdp.no;
  const Factor &pb = mdp.Pb[static_cast<std::size_t>(a)], &po = mdp.Po[static_cast<std::size_t>(a)];
  for (Factor::InnerIterator ib(pb, b); ib; ++ib) {
    for (Factor::InnerIterator io(po, o); io; ++io) {
      row.emplace_back(static_cast<int>(ib.col()) * mdp.no + static_cast<int>(io.col()), ib.value() * io.value());
    }
  }
}

SparseMdp ToExplicit(const FactoredMdp& mdp) {
  SparseMdp out;
  std::vector<std::pair<int, double>> row;
  for (int a = 0; a < mdp.Actions(); ++a) {
    long po = 0;  // entries of the opponent factors of action a, over the contexts
    for (int h = 0; h < mdp.nc; ++h) po += mdp.OpponentFactor(a, h).nonZeros();
    const long ph = mdp.nc > 1 ? mdp.Pc[static_cast<std::size_t>(a)].nonZeros() / mdp.nc : 1;  // per context row
    RowBuilder rows(mdp.States(), static_cast<long>(mdp.Pb[a].nonZeros()) * po * std::max(1L, ph));
    for (int s = 0; s < mdp.States(); ++s) {
      row.clear();
      KroneckerRow(mdp, a, s, row);
      for (const auto& [c, p] : row) rows.Add(c, p);
      rows.NextRow();
    }
    out.P.push_back(rows.Finish());
  }
  out.R = mdp.R;
  out.terminal = mdp.terminal;
  out.held = mdp.held;
  return out;
}

}  // namespace mmrl::solver
