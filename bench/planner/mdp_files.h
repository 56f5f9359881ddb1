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

/// Reads the factored form from `dir` (MdpFileError on any problem, naming file and line).
solver::FactoredMdp ReadFactoredMdp(const std::string& dir);
/// Reads the explicit form: the P_<a>.mtx files when present, else kron(Pb_a, Po_a) of the factors.
solver::SparseMdp ReadExplicitMdp(const std::string& dir);
/// Writes `mdp` into `dir` (created) in the format above; `with_joint` also writes P_<a>.mtx.
void WriteMdp(const solver::FactoredMdp& mdp, const std::string& dir, bool with_joint);

}  // namespace mmrl::bench
