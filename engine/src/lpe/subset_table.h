// The DFA states of the subset construction: sets of NFA states, numbered in the
// order they are first met. Stored end to end in one array and found by hashing, so
// interning a set costs time proportional to its size, not to the number of sets.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace strata::lpe {

class SubsetTable {
 public:
  SubsetTable();

  /// The number of `set` (sorted, without repeats) and whether it is new.
  std::pair<int, bool> intern(std::span<const int> set);
  std::span<const int> members(int id) const;
  std::size_t size() const { return hashes_.size(); }

 private:
  static std::uint64_t hash(std::span<const int> set);
  int find_or_claim_slot(std::span<const int> set, std::uint64_t h) const;
  void grow();

  std::vector<int> elements_;           ///< all sets, end to end
  std::vector<std::size_t> begins_{0};  ///< set i is elements_[begins_[i], begins_[i + 1])
  std::vector<std::uint64_t> hashes_;   ///< of each set
  std::vector<int> slots_;              ///< open addressing: set number or kEmpty
  static constexpr int kEmpty = -1;
};

}  // namespace strata::lpe
