// interleavedSum: sum_{q in [b, e)} term(q) in four interleaved partial sums, s_m = sum of term(q) over q = b + m
// (mod 4), added as (s_0 + s_1) + (s_2 + s_3).
//
// Why. A sparse row (a stencil row, a PPE row, a row of an ILU factor) has 20-30 entries in 2D. Summed into one
// accumulator, its multiply-adds form a chain in which each waits for the previous one (about 4 cycles), and when
// the data sit in cache, as they do for the 10^4-particle cavity PPE, that chain and not memory bounds the row.
// Four independent chains overlap. The order is fixed by q alone, so the result has the same bits for any
// number of threads.
#pragma once
#include <cstdint>

namespace sph {

template <class I, class F> inline double interleavedSum(I b, I e, F term) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  I q = b;
  for (; q + 3 < e; q += 4) {
    s0 += term(q);
    s1 += term(q + 1);
    s2 += term(q + 2);
    s3 += term(q + 3);
  }
  if (q < e) s0 += term(q++);
  if (q < e) s1 += term(q++);
  if (q < e) s2 += term(q);
  return (s0 + s1) + (s2 + s3);
}

} // namespace sph
