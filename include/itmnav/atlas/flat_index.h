// An insert-only hash index from keys to non-negative ints, open addressing with linear probing
// in two flat arrays: no allocation per entry. The relation graph indexes a site's maps and
// pairs with it; std::unordered_map's node per entry made loading a 30,000-edge graph spend
// most of its time in malloc and free.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace itmnav::atlas {

/// splitmix64's finaliser: every bit of the key reaches every bit of the hash.
inline std::uint64_t mixBits(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct IdHash {
  std::uint64_t operator()(long long id) const { return mixBits(static_cast<std::uint64_t>(id)); }
  std::uint64_t operator()(const std::pair<long long, long long>& p) const {
    return mixBits(static_cast<std::uint64_t>(p.first) ^ mixBits(static_cast<std::uint64_t>(p.second)));
  }
};

template <class Key>
class FlatIndex {
 public:
  /// The value of `key`, or -1.
  int find(const Key& key) const {
    if (values_.empty()) return -1;
    for (std::size_t i = slot(key);; i = (i + 1) & mask()) {
      if (values_[i] < 0) return -1;
      if (keys_[i] == key) return values_[i];
    }
  }
  /// Inserts key -> value (>= 0) unless the key is there; returns the key's value and whether
  /// it was inserted.
  std::pair<int, bool> emplace(const Key& key, int value) {
    if (2 * (size_ + 1) > values_.size()) grow(2 * (size_ + 1));
    for (std::size_t i = slot(key);; i = (i + 1) & mask()) {
      if (values_[i] < 0) {
        keys_[i] = key;
        values_[i] = value;
        ++size_;
        return {value, true};
      }
      if (keys_[i] == key) return {values_[i], false};
    }
  }
  /// Room for n keys without rehashing (load factor at most 1/2).
  void reserve(std::size_t n) {
    if (2 * n > values_.size()) grow(2 * n);
  }
  std::size_t size() const { return size_; }

 private:
  std::vector<Key> keys_;
  std::vector<int> values_;  ///< -1: empty slot
  std::size_t size_ = 0;

  std::size_t mask() const { return values_.size() - 1; }
  std::size_t slot(const Key& key) const { return static_cast<std::size_t>(IdHash()(key)) & mask(); }
  void grow(std::size_t at_least) {
    std::size_t capacity = 16;
    while (capacity < at_least) capacity *= 2;
    std::vector<Key> keys = std::move(keys_);
    std::vector<int> values = std::move(values_);
    keys_.assign(capacity, Key{});
    values_.assign(capacity, -1);
    size_ = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (values[i] >= 0) emplace(keys[i], values[i]);
  }
};

}  // namespace itmnav::atlas
