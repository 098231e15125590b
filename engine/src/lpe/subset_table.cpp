#include "lpe/subset_table.h"

#include <algorithm>

namespace strata::lpe {

namespace {

constexpr std::size_t kInitialSlots = 64;

}  // namespace

SubsetTable::SubsetTable() : slots_(kInitialSlots, kEmpty) {}

std::uint64_t SubsetTable::hash(std::span<const int> set) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull ^ set.size();
  for (int s : set) {  // boost's hash_combine, then a splitmix64 multiply-xorshift step
    h ^= std::uint64_t(std::uint32_t(s)) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
  }
  return h ^ (h >> 31);
}

std::span<const int> SubsetTable::members(int id) const {
  return std::span<const int>(elements_).subspan(begins_[id], begins_[id + 1] - begins_[id]);
}

/// The slot holding `set`, or the empty slot where it belongs.
int SubsetTable::find_or_claim_slot(std::span<const int> set, std::uint64_t h) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = h & mask;; i = (i + 1) & mask) {
    const int id = slots_[i];
    if (id == kEmpty) return int(i);
    if (hashes_[id] == h && std::ranges::equal(members(id), set)) return int(i);
  }
}

std::pair<int, bool> SubsetTable::intern(std::span<const int> set) {
  const std::uint64_t h = hash(set);
  const int slot = find_or_claim_slot(set, h);
  if (slots_[slot] != kEmpty) return {slots_[slot], false};
  const int id = int(size());
  slots_[slot] = id;
  hashes_.push_back(h);
  elements_.insert(elements_.end(), set.begin(), set.end());
  begins_.push_back(elements_.size());
  if (2 * size() > slots_.size()) grow();  // at most half full: probes stay short
  return {id, true};
}

void SubsetTable::grow() {
  slots_.assign(2 * slots_.size(), kEmpty);
  const std::size_t mask = slots_.size() - 1;
  for (int id = 0; id < int(size()); ++id) {
    std::size_t i = hashes_[id] & mask;
    while (slots_[i] != kEmpty) i = (i + 1) & mask;
    slots_[i] = id;
  }
}

}  // namespace strata::lpe
