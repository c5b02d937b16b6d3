#pragma once
// Reads fuzz bytes front to back as little-endian fields; past the end every read gives zero.
// Raw 8-byte doubles on purpose: every bit pattern (NaN payloads, infinities, subnormals, -0) is
// reachable, and the seed corpus (written with the same layout) stays easy to generate.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace v2vlp::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  bool empty() const { return n_ == 0; }
  std::size_t remaining() const { return n_; }

  std::uint8_t u8() { return static_cast<std::uint8_t>(read(1)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(read(4)); }
  double f64() {
    const std::uint64_t bits = read(8);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  // Up to max_len bytes (length byte pair first).
  std::string bytes(std::size_t max_len) {
    std::size_t len = static_cast<std::size_t>(read(2));
    if (len > max_len) len = max_len;
    if (len > n_) len = n_;
    std::string s(reinterpret_cast<const char*>(p_), len);
    p_ += len;
    n_ -= len;
    return s;
  }

 private:
  std::uint64_t read(std::size_t k) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < k; ++i) {
      if (n_ == 0) break;
      v |= static_cast<std::uint64_t>(*p_) << (8 * i);
      ++p_;
      --n_;
    }
    return v;
  }
  const std::uint8_t* p_;
  std::size_t n_;
};

}  // namespace v2vlp::fuzz

// An invariant of the code under test failed: a crash libFuzzer records with its input.
#define V2VLP_FUZZ_CHECK(cond)                                                             \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)
