// A partition of 0..n-1 into blocks that can be split by marking elements, in time
// proportional to the marked elements (the refinement step of Hopcroft's
// minimization; internal to lpe/).
#pragma once

#include <span>
#include <vector>

namespace strata::lpe {

class Partition {
 public:
  /// block_of[i]: the initial block of element i, numbered densely from 0.
  explicit Partition(const std::vector<int>& block_of);

  int block_count() const { return int(begin_.size()); }
  int block_of(int element) const { return block_of_[std::size_t(element)]; }
  int block_size(int block) const { return end_[std::size_t(block)] - begin_[std::size_t(block)]; }
  std::span<const int> members(int block) const;

  void mark(int element);
  /// Splits each block with marked and unmarked elements: the marked ones become a
  /// new block. Calls on_split(old block, new block) for each split; clears the marks.
  template <typename OnSplit>
  void split_marked(OnSplit on_split) {
    for (int block : touched_) {
      const int fresh = split_off_marked(block);
      if (fresh >= 0) on_split(block, fresh);
    }
    touched_.clear();
  }

 private:
  /// The new block of `block`'s marked elements, or -1 when all or none were marked.
  int split_off_marked(int block);

  std::vector<int> elements_;  ///< grouped by block
  std::vector<int> location_;  ///< of each element in elements_
  std::vector<int> block_of_;
  std::vector<int> begin_, end_;  ///< each block's range in elements_; marked ones first
  std::vector<int> marked_;       ///< how many of each block's elements are marked
  std::vector<int> touched_;      ///< blocks with marked elements
};

}  // namespace strata::lpe
