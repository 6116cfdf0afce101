// hastar.cpp: HA* and HTheta* over (cell, word id) states, with a flat state hash table.
#include "hastar.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>

#include "common.hpp"
#include "taut/geometry.hpp"
#include "taut/homotopy.hpp"
#include "word_table.hpp"

namespace taut::baselines {

using detail::kStepX;
using detail::kStepY;

struct HomotopyAStar::Impl {
  Grid grid;
  HomotopyWords words;
  LineOfSight los;
  Regions regions;
  detail::LetterTable letters;    // letters of the 8-grid steps
  std::vector<uint32_t> step_id;  // cell * 8 + step -> letter id (0: crosses nothing)

  explicit Impl(const Grid& g) : grid(g), words(g), los(g), regions(g) {
    const int w = g.width(), h = g.height();
    step_id.assign(size_t(w) * h * 8, 0);
    HomotopyWords::Word l;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (g.blocked(x, y)) continue;
        const Point a = centre_point({x, y});
        for (int d = 0; d < 8; ++d) {
          if (!detail::step_allowed(g, x, y, d)) continue;
          const Point b = centre_point({x + kStepX[d], y + kStepY[d]});
          l.clear();
          words.append_segment(l, a, b);
          step_id[(size_t(y) * w + x) * 8 + d] = letters.intern(l, a, b);
        }
      }
  }
};

namespace {

// Open-addressing map from a 64-bit state key to a state index.
class StateIndex {
 public:
  StateIndex() { rehash(1 << 16); }
  // Returns the index stored for key, inserting `fresh` when absent; `inserted` tells which.
  uint32_t find_or_insert(uint64_t key, uint32_t fresh, bool& inserted) {
    if ((size_ + 1) * 2 > slots_.size()) rehash(slots_.size() * 2);
    size_t i = hash(key) & mask_;
    while (true) {
      Slot& s = slots_[i];
      if (s.value == kEmpty) {
        s = {key, fresh};
        ++size_;
        inserted = true;
        return fresh;
      }
      if (s.key == key) {
        inserted = false;
        return s.value;
      }
      i = (i + 1) & mask_;
    }
  }

 private:
  static constexpr uint32_t kEmpty = UINT32_MAX;
  struct Slot {
    uint64_t key = 0;
    uint32_t value = kEmpty;
  };
  static size_t hash(uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return size_t(k);
  }
  void rehash(size_t n) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(n, Slot{});
    mask_ = n - 1;
    size_ = 0;
    bool dummy;
    for (const Slot& s : old)
      if (s.value != kEmpty) find_or_insert(s.key, s.value, dummy);
  }
  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

struct State {
  uint32_t cell;
  uint32_t word;
  uint32_t parent;  // state index, kNoParent for the start
  bool closed;
  double g;
};
constexpr uint32_t kNoParent = UINT32_MAX;

struct OpenEntry {
  double f, g;
  uint32_t id;
  bool operator<(const OpenEntry& o) const {  // std::priority_queue pops the largest
    if (f != o.f) return f > o.f;
    return g < o.g;  // among equal f, deeper first
  }
};

}  // namespace

HomotopyAStar::HomotopyAStar(const Grid& grid) : impl_(std::make_unique<Impl>(grid)) {}
HomotopyAStar::~HomotopyAStar() = default;
HomotopyAStar::HomotopyAStar(HomotopyAStar&&) noexcept = default;
HomotopyAStar& HomotopyAStar::operator=(HomotopyAStar&&) noexcept = default;
const Grid& HomotopyAStar::grid() const {
  return impl_->grid;
}
size_t HomotopyAStar::obstacle_count() const {
  return impl_->words.obstacle_count();
}

QueryResult HomotopyAStar::find_paths(Cell start, Cell goal, const BaselineOptions& options,
                                      GridMethod method) const {
  const Impl& m = *impl_;
  const Grid& g = m.grid;
  detail::validate_query(g, start, goal, options);
  detail::Termination budget(options.budget);
  QueryResult result;
  if (m.regions.label(start) != m.regions.label(goal)) {
    result.reachable = false;
    result.status = Status::exhausted;
    return result;
  }
  const bool theta = method == GridMethod::htheta;
  const int w = g.width();
  const auto cell_of = [w](uint32_t c) { return Cell{int(c % uint32_t(w)), int(c / uint32_t(w))}; };
  const uint32_t goal_cell = uint32_t(goal.y) * uint32_t(w) + uint32_t(goal.x);
  const auto heuristic = [&](Cell c) {
    const double dx = std::abs(c.x - goal.x), dy = std::abs(c.y - goal.y);
    if (theta) return std::sqrt(dx * dx + dy * dy);
    return std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
  };

  detail::WordTable words(m.words, m.letters);
  std::unordered_map<uint64_t, uint32_t> shortcut_letters;  // (from cell, to cell) -> letter id
  StateIndex index;
  std::vector<State> states;
  std::priority_queue<OpenEntry> open;
  Status why = Status::exhausted;
  bool stopped = false;

  // Adds or improves state (cell, word); false when the state cap is reached.
  const auto relax = [&](uint32_t cell, uint32_t word, double gv, uint32_t parent) {
    bool inserted;
    const uint32_t id =
        index.find_or_insert(uint64_t(word) << 32 | cell, uint32_t(states.size()), inserted);
    if (inserted) {
      if (states.size() >= options.max_states) return false;
      states.push_back({cell, word, parent, false, gv});
    } else {
      State& s = states[id];
      if (s.closed || gv >= s.g) return true;
      s.g = gv;
      s.parent = parent;
    }
    open.push({gv + heuristic(cell_of(cell)), gv, id});
    return true;
  };

  const uint32_t start_cell = uint32_t(start.y) * uint32_t(w) + uint32_t(start.x);
  relax(start_cell, 0, 0.0, kNoParent);
  std::vector<Point> pts;
  while (!open.empty()) {
    if (budget.stop(why)) {
      stopped = true;
      break;
    }
    const OpenEntry top = open.top();
    open.pop();
    if (states[top.id].closed || top.g > states[top.id].g) continue;
    states[top.id].closed = true;
    ++result.stats.expansions;
    const State s = states[top.id];
    if (s.cell == goal_cell) {
      pts.clear();
      for (uint32_t i = top.id; i != kNoParent; i = states[i].parent)
        pts.push_back(centre_point(cell_of(states[i].cell)));
      std::reverse(pts.begin(), pts.end());
      result.paths.push_back(detail::make_path(pts, budget.elapsed_ms()));
      if (int(result.paths.size()) >= options.k) {
        why = Status::k_reached;
        stopped = true;
        break;
      }
    }
    const Cell c = cell_of(s.cell);
    const bool has_parent = theta && s.parent != kNoParent;
    const uint32_t p_cell = has_parent ? states[s.parent].cell : 0;
    const Cell pc = cell_of(p_cell);
    const uint32_t p_word = has_parent ? states[s.parent].word : 0;
    const double p_g = has_parent ? states[s.parent].g : 0;
    const uint32_t p_id = s.parent;
    bool full = false;
    for (int d = 0; d < 8 && !full; ++d) {
      if (!detail::step_allowed(g, c.x, c.y, d)) continue;
      const Cell n{c.x + kStepX[d], c.y + kStepY[d]};
      const uint32_t ncell = uint32_t(n.y) * uint32_t(w) + uint32_t(n.x);
      const uint32_t step_word = words.append(s.word, m.step_id[size_t(s.cell) * 8 + d]);
      if (has_parent) {
        const Point a = centre_point(pc), b = centre_point(n);
        if (m.los.legal(a, b)) {
          const uint64_t key = uint64_t(p_cell) << 32 | ncell;
          auto it = shortcut_letters.find(key);
          if (it == shortcut_letters.end())
            it = shortcut_letters.emplace(key, words.letters_of(a, b)).first;
          const uint32_t short_word = words.append(p_word, it->second);
          if (!relax(ncell, short_word, p_g + map_length(a, b), p_id)) {
            full = true;
            break;
          }
          // The shortcut is no longer than the step through s (triangle inequality); the step
          // only matters when it reaches a different class.
          if (short_word == step_word) continue;
        }
      }
      if (!relax(ncell, step_word, s.g + (d < 4 ? 1.0 : std::sqrt(2.0)), top.id)) full = true;
    }
    if (full) {
      why = Status::memory_limit;
      stopped = true;
      break;
    }
  }
  // HA* closes goal states in non-decreasing cost already; Theta*'s shortcuts do not keep that
  // order.
  std::stable_sort(result.paths.begin(), result.paths.end(),
                   [](const Path& a, const Path& b) { return a.length < b.length; });
  result.status = stopped ? why : Status::exhausted;
  result.stats.peak_partial_paths = states.size();
  result.stats.search_ms = budget.elapsed_ms();
  return result;
}

}  // namespace taut::baselines
