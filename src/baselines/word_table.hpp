// word_table.hpp (private to the baselines): interned homotopy words with cached transitions.
//
// A search state carries a word id instead of a word. Appending a segment goes through the
// segment's letter id: most 8-grid steps cross no ray and keep the id; the others look up
// (word id, letter id) in a transition cache and only on a miss ask HomotopyWords for the reduced
// word. This relies on a segment's effect on a word depending only on the letters it crosses,
// which the baseline tests check against HomotopyWords::word on whole polylines.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "fnv1a.hpp"
#include "taut/geometry.hpp"
#include "taut/homotopy.hpp"

namespace taut::baselines::detail {

using Word = HomotopyWords::Word;

struct WordHash {
  size_t operator()(const Word& w) const {
    // FNV-1a over the letters, a 32-bit letter at a time.
    uint64_t h = taut::detail::kGridHashOffset;
    for (int32_t v : w) h = taut::detail::fnv1a_step(h, uint32_t(v));
    return size_t(h ^ (h >> 29));
  }
};

/// The crossing letters of segments, interned: id 0 is "crosses nothing".
class LetterTable {
 public:
  LetterTable() { reps_.push_back({}); }
  /// The id of the letters of segment a->b, `letters` being append_segment({}, a, b).
  uint32_t intern(const Word& letters, Point a, Point b) {
    if (letters.empty()) return 0;
    const auto [it, fresh] = ids_.try_emplace(letters, uint32_t(reps_.size()));
    if (fresh) reps_.push_back({a, b});
    return it->second;
  }
  /// Lookup without insertion; returns UINT32_MAX when absent.
  uint32_t find(const Word& letters) const {
    if (letters.empty()) return 0;
    const auto it = ids_.find(letters);
    return it == ids_.end() ? UINT32_MAX : it->second;
  }
  /// A segment with these letters, used to append them to a word.
  Point rep_a(uint32_t id) const { return reps_[id].a; }
  Point rep_b(uint32_t id) const { return reps_[id].b; }
  size_t size() const { return reps_.size(); }

 private:
  struct Rep {
    Point a, b;
  };
  std::unordered_map<Word, uint32_t, WordHash> ids_;
  std::vector<Rep> reps_;
};

/// Per-query interned words (id 0 = the empty word) over a fixed map-level letter table plus
/// letters met during the query.
class WordTable {
 public:
  WordTable(const HomotopyWords& words, const LetterTable& map_letters)
      : hw_(words), map_letters_(map_letters) {
    words_.emplace_back();
    ids_.emplace(Word{}, 0);
  }

  /// Letter id of segment a->b (ids below map_letters.size() are the map's).
  uint32_t letters_of(Point a, Point b) {
    Word l;
    hw_.append_segment(l, a, b);
    if (l.empty()) return 0;
    const uint32_t m = map_letters_.find(l);
    if (m != UINT32_MAX) return m;
    return uint32_t(map_letters_.size()) + extra_.intern(l, a, b);
  }

  /// The id of reduce(word(wid) . letters(lid)).
  uint32_t append(uint32_t wid, uint32_t lid) {
    if (lid == 0) return wid;
    const uint64_t key = uint64_t(wid) << 32 | lid;
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    Word w = words_[wid];
    if (lid < map_letters_.size())
      hw_.append_segment(w, map_letters_.rep_a(lid), map_letters_.rep_b(lid));
    else
      hw_.append_segment(w, extra_.rep_a(lid - uint32_t(map_letters_.size())),
                         extra_.rep_b(lid - uint32_t(map_letters_.size())));
    const auto [it, fresh] = ids_.try_emplace(w, uint32_t(words_.size()));
    if (fresh) words_.push_back(std::move(w));
    cache_.emplace(key, it->second);
    return it->second;
  }

  const Word& word(uint32_t wid) const { return words_[wid]; }
  size_t size() const { return words_.size(); }

 private:
  const HomotopyWords& hw_;
  const LetterTable& map_letters_;
  LetterTable extra_;
  std::vector<Word> words_;
  std::unordered_map<Word, uint32_t, WordHash> ids_;
  std::unordered_map<uint64_t, uint32_t> cache_;
};

}  // namespace taut::baselines::detail
