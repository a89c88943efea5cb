// The counting operator new and delete (and malloc & co. without a sanitizer). The counters are
// process-wide by nature: they stand in for the allocator itself, which is global.
#include "AllocationCounter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define STAR_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define STAR_SANITIZED 1
#endif
#endif

#ifndef STAR_SANITIZED
extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* __libc_memalign(size_t, size_t);
extern "C" void __libc_free(void*);
#endif

namespace startest::realtime {

namespace {

struct Counts {
  std::atomic<bool> on{false};
  std::atomic<bool> abortOnAllocation{false};
  std::atomic<uint64_t> allocations{0}, deallocations{0};
  std::array<std::atomic<size_t>, 8> firstSizes{};
};

Counts& counts() {
  static Counts c;  // constant-initialised: usable from the first allocation of the process
  return c;
}

thread_local int uncountedDepth = 0;

void noteAllocation(size_t bytes) {
  Counts& c = counts();
  if (!c.on.load(std::memory_order_relaxed) || uncountedDepth > 0) return;
  if (c.abortOnAllocation.load(std::memory_order_relaxed)) std::abort();
  const uint64_t n = c.allocations.fetch_add(1, std::memory_order_relaxed);
  if (n < c.firstSizes.size()) c.firstSizes[n].store(bytes, std::memory_order_relaxed);
}

void noteDeallocation(const void* p) {
  Counts& c = counts();
  if (p && c.on.load(std::memory_order_relaxed) && uncountedDepth == 0)
    c.deallocations.fetch_add(1, std::memory_order_relaxed);
}

#ifdef STAR_SANITIZED
void* rawAlloc(size_t n) { return std::malloc(n); }
void* rawAligned(size_t n, size_t a) { return std::aligned_alloc(a, (n + a - 1) / a * a); }
void rawFree(void* p) { std::free(p); }
#else
void* rawAlloc(size_t n) { return __libc_malloc(n); }
void* rawAligned(size_t n, size_t a) { return __libc_memalign(a, n); }
void rawFree(void* p) { __libc_free(p); }
#endif

void* newOrThrow(size_t n) {
  noteAllocation(n);
  if (void* p = rawAlloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}

void* newAlignedOrThrow(size_t n, std::align_val_t a) {
  noteAllocation(n);
  if (void* p = rawAligned(n ? n : 1, static_cast<size_t>(a))) return p;
  throw std::bad_alloc();
}

void release(void* p) {
  noteDeallocation(p);
  rawFree(p);
}

}  // namespace

std::string AllocationReport::describe() const {
  if (allocations == 0 && deallocations == 0) return "no allocation";
  std::string s = std::to_string(allocations) + (allocations == 1 ? " allocation" : " allocations");
  if (allocations > 0) {
    s += " (first sizes";
    for (size_t i = 0; i < firstSizes.size() && i < allocations; ++i)
      s += (i ? ", " : " ") + std::to_string(firstSizes[i]);
    s += " bytes)";
  }
  return s + ", " + std::to_string(deallocations) +
         (deallocations == 1 ? " deallocation" : " deallocations");
}

AllocationCounter::~AllocationCounter() {
  if (running_) stop();
}

void AllocationCounter::start() {
  Counts& c = counts();
  c.allocations.store(0);
  c.deallocations.store(0);
  for (auto& s : c.firstSizes) s.store(0);
  const char* abortFlag = std::getenv("STAR_ABORT_ON_ALLOCATION");
  c.abortOnAllocation.store(abortFlag && abortFlag[0] == '1');
  running_ = true;
  c.on.store(true, std::memory_order_seq_cst);
}

AllocationReport AllocationCounter::stop() {
  Counts& c = counts();
  c.on.store(false, std::memory_order_seq_cst);
  running_ = false;
  AllocationReport r;
  r.allocations = c.allocations.load();
  r.deallocations = c.deallocations.load();
  for (size_t i = 0; i < r.firstSizes.size(); ++i) r.firstSizes[i] = c.firstSizes[i].load();
  return r;
}

bool AllocationCounter::countsMalloc() {
#ifdef STAR_SANITIZED
  return false;
#else
  return true;
#endif
}

Uncounted::Uncounted() { ++uncountedDepth; }
Uncounted::~Uncounted() { --uncountedDepth; }

}  // namespace startest::realtime

namespace rt = startest::realtime;

void* operator new(size_t n) { return rt::newOrThrow(n); }
void* operator new[](size_t n) { return rt::newOrThrow(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  try {
    return rt::newOrThrow(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](size_t n, const std::nothrow_t&) noexcept {
  try {
    return rt::newOrThrow(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(size_t n, std::align_val_t a) { return rt::newAlignedOrThrow(n, a); }
void* operator new[](size_t n, std::align_val_t a) { return rt::newAlignedOrThrow(n, a); }
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return rt::newAlignedOrThrow(n, a);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return rt::newAlignedOrThrow(n, a);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { rt::release(p); }
void operator delete[](void* p) noexcept { rt::release(p); }
void operator delete(void* p, size_t) noexcept { rt::release(p); }
void operator delete[](void* p, size_t) noexcept { rt::release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { rt::release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { rt::release(p); }
void operator delete(void* p, std::align_val_t) noexcept { rt::release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { rt::release(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { rt::release(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { rt::release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { rt::release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  rt::release(p);
}

#ifndef STAR_SANITIZED
// Everything else of the process (C libraries, the dynamic loader's users) allocates through
// these; operator new above goes to glibc directly, so nothing is counted twice.
extern "C" void* malloc(size_t n) {
  rt::noteAllocation(n);
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t size) {
  rt::noteAllocation(n * size);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, size_t n) {
  rt::noteAllocation(n);
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) {
  rt::noteDeallocation(p);
  __libc_free(p);
}
#endif
