#include "sgHatTree.h"

#include "sgHash.h"
#include "sgLayout.h"

#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace sparsegrid
{

namespace
{
/// A hat by slots (0 and 1: the boundary hats 1 - x and x, numbered 0 and 1; l + 1: level l) and
/// hat numbers per axis.
struct HatKey
{
  std::array<int, 3> Slot;
  std::array<std::uint32_t, 3> Number;

  bool operator==(const HatKey& other) const
  {
    return this->Slot == other.Slot && this->Number == other.Number;
  }
};

struct HatKeyHash
{
  std::size_t operator()(const HatKey& key) const
  {
    const std::uint64_t slots = static_cast<std::uint64_t>(key.Slot[0]) |
      static_cast<std::uint64_t>(key.Slot[1]) << 8 | static_cast<std::uint64_t>(key.Slot[2]) << 16;
    const std::uint64_t xy = key.Number[0] | static_cast<std::uint64_t>(key.Number[1]) << 32;
    return static_cast<std::size_t>(
      HashWord(HashWord(HashWord(HashStart, slots), xy), key.Number[2]));
  }
};

HatKey KeyOf(const HierarchicalPoint& point)
{
  HatKey key;
  for (int d = 0; d < 3; ++d)
  {
    const int l = point.Level[d];
    key.Slot[d] = l == 0 ? static_cast<int>(point.Index[d]) : l + 1;
    key.Number[d] = static_cast<std::uint32_t>(HatOfIndex(l, point.Index[d]));
  }
  return key;
}

/// Slots a path starts from: the boundary hats, or level 1 without boundary.
bool IsRootSlot(int slot, bool boundary)
{
  return boundary ? slot <= 1 : slot == 2;
}

/// Replaces `key` by its parent in the tree (lowering the last axis the path raised); false for
/// a root.
bool ToParent(HatKey& key, bool boundary)
{
  for (int d = 2; d >= 0; --d)
  {
    if (IsRootSlot(key.Slot[d], boundary))
      continue;
    if (key.Slot[d] == 2) // level 1 hangs from the boundary hat x
      key.Number[d] = 1;
    else
      key.Number[d] >>= 1;
    --key.Slot[d];
    return true;
  }
  return false;
}

/// The finer hat along axis d on `side` of the hat `key`; false when there is none.
bool ToChild(HatKey& key, int d, int side)
{
  const int slot = key.Slot[d];
  if (slot == 0 || (slot == 1 && side == 1) || slot > MaxLevel)
    return false;
  key.Number[d] = slot == 1 ? 0 : 2 * key.Number[d] + static_cast<std::uint32_t>(side);
  ++key.Slot[d];
  return true;
}
} // namespace

//------------------------------------------------------------------------------
HatTree::HatTree(const Layout& layout)
{
  const bool boundary = layout.HasBoundary();
  // Every hat with its coefficient, then the hats missing on their paths.
  std::unordered_map<HatKey, std::int64_t, HatKeyHash> hats;
  hats.reserve(static_cast<std::size_t>(layout.GetNumberOfPoints()));
  ForEachPoint(
    layout, [&](std::int64_t k, const HierarchicalPoint& p) { hats.emplace(KeyOf(p), k); });
  ForEachPoint(layout,
    [&](std::int64_t, const HierarchicalPoint& p)
    {
      HatKey up = KeyOf(p);
      while (ToParent(up, boundary) && hats.emplace(up, -1).second)
        ++this->PathNodes;
    });
  if (hats.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    throw std::length_error("a point set of " + std::to_string(hats.size()) +
      " hats and path hats is more than the evaluation tree holds (2^31 - 1)");
  }

  this->Nodes.reserve(hats.size());
  this->Coefficients.reserve(hats.size());
  // Places `key`'s subtree in visiting order; `axis` is the one its path raised last (-1: root).
  auto place = [&](auto&& self, const HatKey& key, int axis) -> std::int32_t
  {
    const auto id = static_cast<std::int32_t>(this->Nodes.size());
    this->Nodes.push_back({ { { { -1, -1 }, { -1, -1 }, { -1, -1 } } } });
    this->Coefficients.push_back(hats.at(key));
    auto children = [&](int d)
    {
      for (int side = 0; side < 2; ++side)
      {
        HatKey child = key;
        if (ToChild(child, d, side) && hats.count(child))
        {
          const std::int32_t node = self(self, child, d);
          this->Nodes[static_cast<std::size_t>(id)].Child.at(
            static_cast<std::size_t>(d))[static_cast<std::size_t>(side)] = node;
        }
      }
    };
    for (int d = axis + 1; d < 3; ++d)
      children(d);
    if (axis >= 0)
      children(axis);
    return id;
  };
  const int first = boundary ? 0 : 2, last = boundary ? 2 : 3;
  for (int z = first; z < last; ++z)
    for (int y = first; y < last; ++y)
      for (int x = first; x < last; ++x)
      {
        const HatKey root = { { x, y, z },
          { static_cast<std::uint32_t>(x == 1), static_cast<std::uint32_t>(y == 1),
            static_cast<std::uint32_t>(z == 1) } };
        this->Roots.push_back(hats.count(root) ? place(place, root, -1) : -1);
      }
}

} // namespace sparsegrid
