// Replaced global allocation functions: every operator new / new[] (plain, nothrow, aligned)
// of the process goes through here and is counted.
#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace
{
// Per thread: the cycle runs on the benchmark's thread, and what the publisher threads
// allocate (their message copies) is not the cycle's.
thread_local std::size_t t_allocations = 0;

void * allocate(std::size_t size, std::size_t align = 0)
{
  ++t_allocations;
  if (size == 0) {
    size = 1;
  }
  void * p = nullptr;
  if (align > alignof(std::max_align_t)) {
    size = (size + align - 1) / align * align;
    p = std::aligned_alloc(align, size);
  } else {
    p = std::malloc(size);
  }
  return p;
}
}  // namespace

namespace bench
{
std::size_t allocations() { return t_allocations; }
}  // namespace bench

void * operator new(std::size_t size)
{
  if (void * p = allocate(size)) {
    return p;
  }
  throw std::bad_alloc();
}
void * operator new[](std::size_t size)
{
  if (void * p = allocate(size)) {
    return p;
  }
  throw std::bad_alloc();
}
void * operator new(std::size_t size, const std::nothrow_t &) noexcept { return allocate(size); }
void * operator new[](std::size_t size, const std::nothrow_t &) noexcept { return allocate(size); }
void * operator new(std::size_t size, std::align_val_t align)
{
  if (void * p = allocate(size, static_cast<std::size_t>(align))) {
    return p;
  }
  throw std::bad_alloc();
}
void * operator new[](std::size_t size, std::align_val_t align)
{
  if (void * p = allocate(size, static_cast<std::size_t>(align))) {
    return p;
  }
  throw std::bad_alloc();
}
void * operator new(std::size_t size, std::align_val_t align, const std::nothrow_t &) noexcept
{
  return allocate(size, static_cast<std::size_t>(align));
}
void * operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t &) noexcept
{
  return allocate(size, static_cast<std::size_t>(align));
}
void operator delete(void * p) noexcept { std::free(p); }
void operator delete[](void * p) noexcept { std::free(p); }
void operator delete(void * p, std::size_t) noexcept { std::free(p); }
void operator delete[](void * p, std::size_t) noexcept { std::free(p); }
void operator delete(void * p, const std::nothrow_t &) noexcept { std::free(p); }
void operator delete[](void * p, const std::nothrow_t &) noexcept { std::free(p); }
void operator delete(void * p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void * p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void * p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void * p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void * p, std::align_val_t, const std::nothrow_t &) noexcept { std::free(p); }
void operator delete[](void * p, std::align_val_t, const std::nothrow_t &) noexcept
{
  std::free(p);
}
