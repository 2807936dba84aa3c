#include "sgHatTree.h"

#include "sgHash.h"
#include "sgLayout.h"
#include "sgMemory.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace sparsegrid
{

namespace
{
/// Nodes at most in the coarse part that every descent starts in (8192 x 32 bytes: in L2).
constexpr std::int64_t MaxCoarseNodes = 8192;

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

/// Replaces `key` by its parent in the tree (lowering the last axis the path raised) and says
/// which child it was: along `axis`, on `side`; false for a root.
bool ToParent(HatKey& key, bool boundary, int& axis, int& side)
{
  for (int d = 2; d >= 0; --d)
  {
    if (IsRootSlot(key.Slot[d], boundary))
      continue;
    axis = d;
    side = key.Slot[d] == 2 ? 0 : static_cast<int>(key.Number[d] & 1);
    // Level 1 hangs from the boundary hat x.
    key.Number[d] = key.Slot[d] == 2 ? 1 : key.Number[d] >> 1;
    --key.Slot[d];
    return true;
  }
  return false;
}

/// The level sum |l|_1 that selects subspaces (level 0 counts 1): it never falls along a path.
int LevelSum(const HatKey& key)
{
  return std::max(key.Slot[0] - 1, 1) + std::max(key.Slot[1] - 1, 1) + std::max(key.Slot[2] - 1, 1);
}

/// The roots in z, y, x order: the products of boundary hats, or the hat of level 1.
std::vector<HatKey> RootKeys(bool boundary)
{
  std::vector<HatKey> roots;
  const int first = boundary ? 0 : 2, last = boundary ? 2 : 3;
  for (int z = first; z < last; ++z)
    for (int y = first; y < last; ++y)
      for (int x = first; x < last; ++x)
        roots.push_back({ { x, y, z },
          { static_cast<std::uint32_t>(x == 1), static_cast<std::uint32_t>(y == 1),
            static_cast<std::uint32_t>(z == 1) } });
  return roots;
}

using Children = std::array<std::array<std::int32_t, 2>, 3>;

/// Calls visit(node) for the nodes below `roots` in the order a descent visits them (a node's
/// children along the axes after the one its path raised last, then along that one, left before
/// right); a node's subtree is skipped where visit returns false.
template <typename Visit>
void VisitInOrder(
  const std::vector<Children>& children, const std::vector<std::int32_t>& roots, Visit&& visit)
{
  auto walk = [&](auto&& self, std::int32_t node, int axis) -> void
  {
    if (!visit(node))
      return;
    const Children& below = children[static_cast<std::size_t>(node)];
    auto along = [&](int d)
    {
      for (const std::int32_t child : below[static_cast<std::size_t>(d)])
        if (child >= 0)
          self(self, child, d);
    };
    for (int d = axis + 1; d < 3; ++d)
      along(d);
    if (axis >= 0)
      along(axis);
  };
  for (const std::int32_t root : roots)
    if (root >= 0)
      walk(walk, root, -1);
}

/// The largest level sum whose hats and all coarser ones are at most MaxCoarseNodes.
int CoarseLevelSum(const std::vector<HatKey>& keys)
{
  std::vector<std::int64_t> count(3 * (MaxLevel + 1) + 1, 0);
  for (const HatKey& key : keys)
    ++count[static_cast<std::size_t>(LevelSum(key))];
  std::int64_t total = 0;
  int sum = 0;
  while (sum + 1 < static_cast<int>(count.size()) &&
    total + count[static_cast<std::size_t>(sum + 1)] <= MaxCoarseNodes)
    total += count[static_cast<std::size_t>(++sum)];
  return sum;
}
} // namespace

//------------------------------------------------------------------------------
HatTree::HatTree(const Layout& layout)
{
  const bool boundary = layout.HasBoundary();
  // Hats numbered as their coefficients, then the path hats they lack, as their children show up.
  std::vector<HatKey> keys;
  keys.reserve(static_cast<std::size_t>(layout.GetNumberOfPoints()));
  ForEachPoint(layout, [&](std::int64_t, const HierarchicalPoint& p) { keys.push_back(KeyOf(p)); });
  std::unordered_map<HatKey, std::int32_t, HatKeyHash> numbers;
  numbers.reserve(keys.size());
  auto add = [&](const HatKey& key)
  {
    const auto [at, added] = numbers.emplace(key, static_cast<std::int32_t>(keys.size()));
    if (added &&
      numbers.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
      throw std::length_error("a point set of more than 2^31 - 2 hats and path hats is more than "
                              "the evaluation tree holds");
    return at->second;
  };
  for (std::size_t k = 0; k < keys.size(); ++k)
    numbers.emplace(keys[k], static_cast<std::int32_t>(k));
  std::vector<Children> children(keys.size(), { { { -1, -1 }, { -1, -1 }, { -1, -1 } } });
  for (std::size_t k = 0; k < keys.size(); ++k) // grows with the path hats appended
  {
    HatKey parent = keys[k];
    int axis = 0, side = 0;
    if (!ToParent(parent, boundary, axis, side))
      continue;
    const std::int32_t p = add(parent);
    if (static_cast<std::size_t>(p) == keys.size())
    {
      keys.push_back(parent);
      children.push_back({ { { -1, -1 }, { -1, -1 }, { -1, -1 } } });
    }
    children[static_cast<std::size_t>(p)][static_cast<std::size_t>(axis)]
            [static_cast<std::size_t>(side)] = static_cast<std::int32_t>(k);
  }
  const auto hats = static_cast<std::int32_t>(layout.GetNumberOfPoints());
  this->PathNodes = static_cast<std::int64_t>(keys.size()) - hats;
  std::vector<std::int32_t> roots;
  for (const HatKey& root : RootKeys(boundary))
  {
    const auto found = numbers.find(root);
    roots.push_back(found == numbers.end() ? -1 : found->second);
  }

  // Node numbers: the coarse hats every descent starts with, then the others, each part in
  // visiting order.
  const int coarse = CoarseLevelSum(keys);
  std::vector<std::int32_t> node(keys.size(), -1);
  std::int32_t next = 0;
  for (const bool fine : { false, true })
  {
    VisitInOrder(children, roots,
      [&](std::int32_t k)
      {
        const bool isFine = LevelSum(keys[static_cast<std::size_t>(k)]) > coarse;
        if (isFine == fine)
          node[static_cast<std::size_t>(k)] = next++;
        return fine || !isFine; // the coarse part ends where a hat is fine
      });
    if (!fine)
      this->CoarseNodes = next;
  }
  this->Nodes.resize(keys.size());
  this->Coefficients.resize(keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k)
  {
    const auto n = static_cast<std::size_t>(node[k]);
    this->Coefficients[n] = static_cast<std::int64_t>(k) < hats ? static_cast<std::int64_t>(k) : -1;
    for (std::size_t d = 0; d < 3; ++d)
      for (std::size_t side = 0; side < 2; ++side)
      {
        const std::int32_t child = children[k][d][side];
        this->Nodes[n].Child[d][side] = child < 0 ? -1 : node[static_cast<std::size_t>(child)];
      }
  }
  for (const std::int32_t root : roots)
    this->Roots.push_back(root < 0 ? -1 : node[static_cast<std::size_t>(root)]);
  AdviseHugePages(this->Nodes.data(), this->Nodes.size() * sizeof(Node));
}

} // namespace sparsegrid
