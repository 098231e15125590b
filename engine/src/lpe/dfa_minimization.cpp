#include "lpe/dfa_minimization.h"

#include <map>
#include <span>
#include <utility>

#include "lpe/partition.h"

namespace strata::lpe {

namespace {

/// The inverse of a DFA's table: for each symbol and state, the states moving there.
class Predecessors {
 public:
  explicit Predecessors(const Dfa& dfa)
      : n_(dfa.state_count()), begin_(n_ * kSymbolCount + 1, 0), from_(n_ * kSymbolCount) {
    for (std::size_t q = 0; q < n_; ++q)
      for (int sym = 0; sym < kSymbolCount; ++sym) ++begin_[key(sym, dfa.next(q, sym)) + 1];
    for (std::size_t k = 1; k < begin_.size(); ++k) begin_[k] += begin_[k - 1];
    std::vector<std::size_t> fill(begin_.begin(), begin_.end() - 1);
    for (std::size_t q = 0; q < n_; ++q)
      for (int sym = 0; sym < kSymbolCount; ++sym) from_[fill[key(sym, dfa.next(q, sym))]++] = int(q);
  }

  std::span<const int> of(int sym, int state) const {
    const std::size_t k = key(sym, state);
    return std::span<const int>(from_).subspan(begin_[k], begin_[k + 1] - begin_[k]);
  }

 private:
  std::size_t key(int sym, int state) const { return std::size_t(sym) * n_ + std::size_t(state); }

  std::size_t n_;
  std::vector<std::size_t> begin_;
  std::vector<int> from_;
};

/// States from which some path reaches an accepting state (found backwards).
std::vector<bool> live_states(const Dfa& dfa, const Predecessors& predecessors) {
  std::vector<bool> live(dfa.state_count(), false);
  std::vector<int> todo;
  for (std::size_t d = 0; d < dfa.state_count(); ++d)
    if (dfa.accept[d]) live[d] = true, todo.push_back(int(d));
  while (!todo.empty()) {
    const int t = todo.back();
    todo.pop_back();
    for (int sym = 0; sym < kSymbolCount; ++sym)
      for (int q : predecessors.of(sym, t))
        if (!live[std::size_t(q)]) live[std::size_t(q)] = true, todo.push_back(q);
  }
  return live;
}

/// The coarsest blocks that no path can tell apart: states start grouped by (live,
/// accept mask) and blocks split until every symbol maps each block into one block.
Partition equivalence_classes(const Dfa& dfa, const Predecessors& predecessors, const std::vector<bool>& live) {
  std::map<std::pair<bool, RuleMask>, int> initial_ids;
  std::vector<int> initial(dfa.state_count());
  for (std::size_t d = 0; d < dfa.state_count(); ++d)
    initial[d] =
        initial_ids.emplace(std::make_pair(bool(live[d]), dfa.accept[d]), int(initial_ids.size())).first->second;
  Partition partition(initial);

  std::vector<int> pending;  // blocks still to split the others by
  std::vector<bool> is_pending;
  const auto add_pending = [&](int block) {
    if (std::size_t(block) >= is_pending.size()) is_pending.resize(std::size_t(block) + 1, false);
    if (!is_pending[std::size_t(block)]) is_pending[std::size_t(block)] = true, pending.push_back(block);
  };
  for (int b = 0; b < partition.block_count(); ++b) add_pending(b);
  std::vector<int> splitter;
  while (!pending.empty()) {
    const int block = pending.back();
    pending.pop_back();
    is_pending[std::size_t(block)] = false;
    const auto members = partition.members(block);
    splitter.assign(members.begin(), members.end());  // the block itself may split below
    for (int sym = 0; sym < kSymbolCount; ++sym) {
      for (int t : splitter)
        for (int q : predecessors.of(sym, t)) partition.mark(q);
      // Hopcroft: when the split block is not pending, its smaller half suffices.
      partition.split_marked([&](int old_block, int new_block) {
        if (std::size_t(old_block) < is_pending.size() && is_pending[std::size_t(old_block)])
          add_pending(new_block);
        else
          add_pending(partition.block_size(new_block) < partition.block_size(old_block) ? new_block : old_block);
      });
    }
  }
  return partition;
}

}  // namespace

Dfa minimize(const Dfa& dfa) {
  const Predecessors predecessors(dfa);
  const std::vector<bool> live = live_states(dfa, predecessors);
  const Partition classes = equivalence_classes(dfa, predecessors, live);

  std::vector<std::int32_t> state_of_class(std::size_t(classes.block_count()), LpeAutomaton::kDeadState);
  Dfa out;
  for (std::size_t d = 0; d < dfa.state_count(); ++d) {
    auto& state = state_of_class[std::size_t(classes.block_of(int(d)))];
    if (live[d] && state == LpeAutomaton::kDeadState) {
      state = std::int32_t(out.accept.size());
      out.accept.push_back(dfa.accept[d]);
    }
  }
  const auto map_state = [&](std::int32_t d) { return state_of_class[std::size_t(classes.block_of(d))]; };
  out.table.assign(out.state_count() * kSymbolCount, LpeAutomaton::kDeadState);
  for (std::size_t d = 0; d < dfa.state_count(); ++d) {
    const std::int32_t m = map_state(std::int32_t(d));
    if (m == LpeAutomaton::kDeadState) continue;
    for (int sym = 0; sym < kSymbolCount; ++sym)
      out.table[std::size_t(m) * kSymbolCount + std::size_t(sym)] = map_state(dfa.next(d, sym));
  }
  out.start = map_state(dfa.start);
  return out;
}

}  // namespace strata::lpe
