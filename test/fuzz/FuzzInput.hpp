#pragma once
// What the fuzz targets share: reading typed values off a fuzzer's bytes (running out
// gracefully: what is missing reads as 0), and stopping on a broken contract.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace starfuzz {

// Aborts, so that libFuzzer (or the replay driver's test) reports the input.
[[noreturn]] inline void contractBroken(const char* who, const char* what) {
  std::fprintf(stderr, "%s: contract broken: %s\n", who, what);
  std::abort();
}

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  // Any bit pattern: NaN, inf, subnormals and huge values included.
  double anyDouble() {
    uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= uint64_t(byte()) << (8 * i);
    double d = 0;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  // Mostly plausible values (within +-range), sometimes anything: finds more than raw bits.
  double plausible(double range) {
    const uint8_t kind = byte();
    if (kind < 16) return anyDouble();
    const uint16_t v = uint16_t(byte() | (byte() << 8));
    return range * (double(v) / 32767.5 - 1.0);
  }
  std::string rest() {
    std::string s(reinterpret_cast<const char*>(data_ + pos_), size_ - pos_);
    pos_ = size_;
    return s;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace starfuzz
