#pragma once
/// @file Open-addressing hash table keyed by VoxelKey (linear probing, tombstones), internal to the
/// map module. A look-up touches one or two cache lines — std::unordered_map chases a bucket and a
/// node pointer — which is most of a nearest-plane query once the map outgrows the caches.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <fire_livwo/map/voxel_key.hpp>

namespace fire_livwo {
namespace detail {

/// Hash table VoxelKey → Value (Value default-constructible and copyable). Pointers returned by
/// find() stay valid until the next insertion.
template <typename Value>
class VoxelTable {
 public:
  /// Number of keys stored.
  std::size_t size() const { return size_; }
  /// True when no key is stored.
  bool empty() const { return size_ == 0; }

  /// Removes every key (keeps the slot array).
  void clear() {
    for (Slot& s : slots_) s.state = kEmpty;
    size_ = 0;
    used_ = 0;
  }

  /// Makes room for `n` keys without rehashing.
  void reserve(std::size_t n) {
    if (2 * n > slots_.size()) rehash(capacity_for(n));
  }

  /// The value of `key`, or nullptr.
  Value* find(const VoxelKey& key) {
    const std::size_t i = locate(key);
    return i == kNone ? nullptr : &slots_[i].value;
  }
  /// The value of `key`, or nullptr.
  const Value* find(const VoxelKey& key) const {
    const std::size_t i = locate(key);
    return i == kNone ? nullptr : &slots_[i].value;
  }

  /// Inserts `key` with `value` unless present; returns the stored value and whether it was
  /// inserted.
  std::pair<Value*, bool> try_emplace(const VoxelKey& key, const Value& value) {
    if (Value* v = find(key)) return {v, false};
    if (2 * (used_ + 1) > slots_.size()) rehash(capacity_for(size_ + 1));
    std::size_t i = VoxelKeyHash{}(key)&mask_;
    while (slots_[i].state == kFull) i = (i + 1) & mask_;
    if (slots_[i].state == kEmpty) ++used_;
    slots_[i].key = key;
    slots_[i].value = value;
    slots_[i].state = kFull;
    ++size_;
    return {&slots_[i].value, true};
  }

  /// Calls f(key, value) for every stored key (in slot order).
  template <typename F>
  void for_each(F&& f) const {
    for (const Slot& s : slots_) {
      if (s.state == kFull) f(s.key, s.value);
    }
  }

  /// Removes every key for which pred(key, value) is true (pred may release what the value
  /// refers to); returns how many were removed.
  template <typename Pred>
  std::size_t erase_if(Pred&& pred) {
    std::size_t removed = 0;
    for (Slot& s : slots_) {
      if (s.state == kFull && pred(s.key, s.value)) {
        s.state = kTombstone;
        --size_;
        ++removed;
      }
    }
    return removed;
  }

 private:
  static constexpr std::uint8_t kEmpty = 0, kFull = 1, kTombstone = 2;
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  struct Slot {
    VoxelKey key;
    Value value{};
    std::uint8_t state = kEmpty;
  };

  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c < 2 * n + 2) c <<= 1;  // load factor (with tombstones) ≤ 1/2
    return c;
  }

  std::size_t locate(const VoxelKey& key) const {
    if (slots_.empty()) return kNone;
    std::size_t i = VoxelKeyHash{}(key)&mask_;
    while (true) {
      const Slot& s = slots_[i];
      if (s.state == kEmpty) return kNone;
      if (s.state == kFull && s.key == key) return i;
      i = (i + 1) & mask_;
    }
  }

  void rehash(std::size_t capacity) {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(capacity, Slot{});
    mask_ = capacity - 1;
    size_ = 0;
    used_ = 0;
    for (const Slot& s : old) {
      if (s.state != kFull) continue;
      std::size_t i = VoxelKeyHash{}(s.key) & mask_;
      while (slots_[i].state == kFull) i = (i + 1) & mask_;
      slots_[i] = s;
      ++size_;
      ++used_;
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;  // keys stored
  std::size_t used_ = 0;  // slots not empty (keys + tombstones)
  std::size_t mask_ = 0;
};

}  // namespace detail
}  // namespace fire_livwo
