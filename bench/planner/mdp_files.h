// The benchmark MDP interchange format (written by gen_mdp.py; `mmrl export-mdp` writes it too),
// so any solver can be run on the same models. In a folder:
//   Pb_<a>.mtx, Po_<a>.mtx  factors (nb x nb, no x no), Matrix Market coordinate real general
//   P_<a>.mtx               optional explicit joint matrix kron(Pb_a, Po_a) (S x S)
//   R.mtx                   expected rewards, Matrix Market array real general, S x A, column-major
//   terminal.txt            S lines of 0 or 1
// States are s = b * no + o (0-based; Matrix Market is 1-based). Terminal states have V = 0 and
// are never updated; P files are the pure Kronecker products (terminal rows not modified).
#pragma once

#include <stdexcept>
#include <string>

#include "solver/factored_mdp.h"
#include "solver/sparse_mdp.h"

namespace mmrl::bench {

/// A file of the format that cannot be read: the message names the file and line.
class MdpFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The largest matrix dimension and state count the readers accept (the solvers' 32-bit indices).
inline constexpr long kMaxMdpDimension = 2147483647;

/// Every file is checked before it is used: sizes against 32-bit indices and against the bytes
/// the file holds (before anything is allocated), every probability finite and in [0, 1], every
/// row of a factor (and every non-terminal row of a joint matrix) summing to 1 within 1e-6, every
/// reward finite, and the files listed in meta.json present with the sizes it records.
/// Reads the factored form from `dir` (MdpFileError on any problem, naming file and line); the
/// dense copies are left empty (FactoredMdp::Densify fills them).
solver::FactoredMdp ReadFactoredMdp(const std::string& dir);
/// Reads the explicit form: the P_<a>.mtx files when present, else kron(Pb_a, Po_a) of the factors.
solver::SparseMdp ReadExplicitMdp(const std::string& dir);
/// Throws MdpFileError unless `dir` can be written: absent, empty, or an MDP folder (meta.json).
void CheckMdpOutput(const std::string& dir);
/// Writes `mdp` into `dir` in the format above, whole: into a sibling folder renamed into place,
/// replacing an older MDP folder there (never mixing its files with the new ones); `with_joint`
/// also writes P_<a>.mtx. meta.json lists the files and their sizes.
void WriteMdp(const solver::FactoredMdp& mdp, const std::string& dir, bool with_joint);

}  // namespace mmrl::bench
