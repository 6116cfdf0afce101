// fuzz_common.hpp: what the libFuzzer targets share: reading bytes, small maps, the crash rule.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "taut/grid.hpp"

namespace taut::fuzz {

/// Consumes the fuzzer's bytes from the front; reads past the end give zeros.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  bool bit() {
    if (bits_left_ == 0) {
      bits_ = byte();
      bits_left_ = 8;
    }
    --bits_left_;
    return (bits_ >> bits_left_) & 1;
  }
  std::string_view rest() const {
    return {reinterpret_cast<const char*>(data_) + std::min(pos_, size_),
            size_ - std::min(pos_, size_)};
  }
  bool empty() const { return pos_ >= size_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  uint8_t bits_ = 0;
  int bits_left_ = 0;
};

/// A map of 1..max_side x 1..max_side cells: two size bytes, then one bit per cell (row-major,
/// 1 = blocked; missing bits are free).
inline Grid small_grid(Bytes& in, int max_side) {
  const int w = 1 + in.byte() % max_side, h = 1 + in.byte() % max_side;
  Grid grid(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) grid.set_blocked(x, y, in.bit());
  return grid;
}

/// A few fixed maps the file targets check their input against.
inline Grid fixed_grid(unsigned which) {
  static const std::vector<std::vector<std::string>> kMaps = {
      {".......", ".......", "..@@...", ".......", "......."},  // tests/maps/cli_block.map
      {"..@..", "..@..", "..@.."},                              // tests/maps/cli_wall.map
      {"@....@", ".@..@.", "......", ".@@...", "....@."},
      {"."},
  };
  const auto& rows = kMaps[which % kMaps.size()];
  Grid grid(int(rows[0].size()), int(rows.size()));
  for (size_t y = 0; y < rows.size(); ++y)
    for (size_t x = 0; x < rows[y].size(); ++x) grid.set_blocked(int(x), int(y), rows[y][x] == '@');
  return grid;
}
inline constexpr unsigned kFixedGrids = 4;

/// The nearest free cell at or after c in row-major order, wrapping; false when there is none.
inline bool free_cell(const Grid& grid, Cell& c) {
  const int n = grid.width() * grid.height();
  const int first = c.y * grid.width() + c.x;
  for (int i = 0; i < n; ++i) {
    const int at = (first + i) % n;
    const Cell d{at % grid.width(), at / grid.width()};
    if (!grid.blocked(d)) {
      c = d;
      return true;
    }
  }
  return false;
}

/// A broken property: print it and abort, so libFuzzer saves the input as a crash. Built into
/// the replay test (tests/test_fuzz_replay.cpp) it throws instead, so the test names the input.
[[noreturn]] inline void fail(const std::string& what) {
#ifdef TAUT_FUZZ_REPLAY
  throw std::logic_error("fuzz property failed: " + what);
#else
  std::fprintf(stderr, "fuzz property failed: %s\n", what.c_str());
  std::abort();
#endif
}
inline void require(bool ok, const std::string& what) {
  if (!ok) fail(what);
}

}  // namespace taut::fuzz
