// The stack of a ray traversal. A tree knows at build time how many entries
// its traversal can hold at most (stack_bound); when that fits in N the
// entries live in an uninitialised array inside the traversal's own frame,
// so a ray allocates nothing; only a tree deeper (or wider) than N, which
// only a file can give, falls back to the heap.
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

namespace scenetree {

template <class T, std::size_t N>
class BoundedStack {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  /// `bound`: the most entries that will ever be pushed at once.
  explicit BoundedStack(std::size_t bound) {
    if (bound > N) {
      heap_.resize(bound);
      data_ = heap_.data();
    }
  }
  BoundedStack(const BoundedStack&) = delete;
  BoundedStack& operator=(const BoundedStack&) = delete;

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  std::span<const T> view() const { return {data_, size_}; }

  void push(const T& value) { std::construct_at(data_ + size_++, value); }
  T pop() { return data_[--size_]; }
  /// Makes room for `count` entries on top, filled by the caller.
  T* grow(std::size_t count) {
    T* top = data_ + size_;
    size_ += count;
    return top;
  }

 private:
  // Raw bytes, not T[N]: T's default member initialisers would otherwise be
  // run over the whole array for every ray.
  alignas(T) std::byte fixed_[N * sizeof(T)];
  T* data_ = reinterpret_cast<T*>(fixed_);
  std::size_t size_ = 0;
  std::vector<T> heap_;  // only when the bound exceeds N
};

/// The most entries a depth-first traversal stack holds on a tree whose
/// nodes are numbered so that children follow their parent (root = 0):
/// popping a node with c children pushes at most c, and the c - 1 not taken
/// first wait below the first one's subtree, so the stack peaks at the
/// deepest push. `child_count(i)` is 0 for a leaf; `child(i, k)` the k-th.
template <class ChildCount, class Child>
std::size_t stack_bound(std::size_t node_count, const ChildCount& child_count, const Child& child) {
  std::vector<std::size_t> waiting(node_count, 0);  // entries below node i's on the stack
  std::size_t bound = 1;                            // the root
  for (std::size_t i = 0; i < node_count; ++i) {
    const auto count = static_cast<std::size_t>(child_count(i));
    if (count == 0) continue;
    bound = std::max(bound, waiting[i] + count);
    for (std::size_t k = 0; k < count; ++k) {
      const auto c = static_cast<std::size_t>(child(i, k));
      waiting[c] = std::max(waiting[c], waiting[i] + count - 1);
    }
  }
  return bound;
}

}  // namespace scenetree
