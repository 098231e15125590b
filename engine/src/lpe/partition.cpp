#include "lpe/partition.h"

#include <algorithm>
#include <numeric>
#include <utility>

namespace strata::lpe {

Partition::Partition(const std::vector<int>& block_of)
    : elements_(block_of.size()), location_(block_of.size()), block_of_(block_of) {
  const int blocks = block_of.empty() ? 0 : *std::ranges::max_element(block_of) + 1;
  begin_.assign(std::size_t(blocks), 0);
  for (int b : block_of) ++begin_[std::size_t(b)];  // sizes, then their running sums
  std::exclusive_scan(begin_.begin(), begin_.end(), begin_.begin(), 0);
  end_ = begin_;
  for (std::size_t i = 0; i < block_of.size(); ++i) {
    const int at = end_[std::size_t(block_of[i])]++;
    elements_[std::size_t(at)] = int(i);
    location_[i] = at;
  }
  marked_.assign(std::size_t(blocks), 0);
}

std::span<const int> Partition::members(int block) const {
  return std::span<const int>(elements_).subspan(std::size_t(begin_[std::size_t(block)]),
                                                 std::size_t(block_size(block)));
}

void Partition::mark(int element) {
  const auto b = std::size_t(block_of_[std::size_t(element)]);
  const int at = location_[std::size_t(element)];
  const int first_unmarked = begin_[b] + marked_[b];
  if (at < first_unmarked) return;  // already marked
  const int other = elements_[std::size_t(first_unmarked)];
  std::swap(elements_[std::size_t(at)], elements_[std::size_t(first_unmarked)]);
  location_[std::size_t(other)] = at;
  location_[std::size_t(element)] = first_unmarked;
  if (marked_[b]++ == 0) touched_.push_back(int(b));
}

int Partition::split_off_marked(int block) {
  const auto b = std::size_t(block);
  const int marked = std::exchange(marked_[b], 0);
  if (marked == block_size(block)) return -1;
  const int fresh = block_count();
  begin_.push_back(begin_[b]);
  end_.push_back(begin_[b] + marked);
  marked_.push_back(0);
  begin_[b] += marked;
  for (int e : members(fresh)) block_of_[std::size_t(e)] = fresh;
  return fresh;
}

}  // namespace strata::lpe
