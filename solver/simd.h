// Which instruction set the solver's hot loops use. The loops are compiled twice, for the baseline
// x86-64 and for AVX2 (picked at run time when the CPU has it); neither uses fused multiply-add,
// so both round every operation alike and give the same bits (tested). AllowAvx2(false) forces
// the baseline, for tests and for comparing on one machine.
#pragma once

namespace mmrl::solver {

/// Allows (default) or forbids the AVX2 versions of the solver's kernels.
void AllowAvx2(bool allow);
/// True when the AVX2 versions run (allowed and supported by this CPU).
bool UsingAvx2();

}  // namespace mmrl::solver
