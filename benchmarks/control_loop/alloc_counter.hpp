// Heap allocations of the calling thread (the cycle's), counted by the replaced global operator new
// (alloc_counter.cpp). Single-threaded use: read before and after a loop.
#ifndef MULINEX_BENCH__ALLOC_COUNTER_HPP_
#define MULINEX_BENCH__ALLOC_COUNTER_HPP_

#include <cstddef>

namespace bench
{
std::size_t allocations();
}  // namespace bench

#endif  // MULINEX_BENCH__ALLOC_COUNTER_HPP_
