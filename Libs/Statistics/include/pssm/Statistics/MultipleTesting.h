#pragma once
// Corrections for many simultaneous tests.
#include "pssm/Common/Types.h"

namespace pssm {

/// Benjamini-Hochberg adjusted p-values (false discovery rate): for sorted p_(1) <= ... <= p_(m),
/// adj_(i) = min_{j >= i} min(1, m p_(j) / j), returned in the input order. Rejecting
/// adj <= q controls the FDR at q for independent or positively dependent tests.
/// InvalidArgument for values outside [0, 1] or NaN.
Vector benjaminiHochberg(const Vector& pValues);

}  // namespace pssm
