#include "vdrrSectionBvh.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vdrr
{

namespace
{
constexpr int Bins = 16;

double
HalfArea(const Eigen::AlignedBox3d & b)
{
  if (b.isEmpty())
  {
    return 0;
  }
  const Eigen::Vector3d e = b.sizes();
  return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
}

/** Round a double bound outward to float, so that the float box contains the double one. */
float
Down(double x)
{
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x)
  {
    f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  }
  return f;
}

float
Up(double x)
{
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x)
  {
    f = std::nextafter(f, std::numeric_limits<float>::infinity());
  }
  return f;
}
} // namespace

struct SectionBvh::Build
{
  const std::vector<Eigen::AlignedBox3d> & boxes;
  std::vector<Eigen::Vector3d> centroids;
  std::vector<int> items; ///< permuted into leaf order by the build
  unsigned maximumLeafSize;
  SectionBvh & bvh;

  std::uint32_t Node(int begin, int end, unsigned depth)
  {
    const auto index = static_cast<std::uint32_t>(bvh.m_Nodes.size());
    bvh.m_Nodes.emplace_back();
    bvh.m_Depth = std::max(bvh.m_Depth, depth);
    Eigen::AlignedBox3d bounds;
    Eigen::AlignedBox3d centroidBounds;
    for (int i = begin; i < end; ++i)
    {
      const int item = items[i];
      bounds.extend(boxes[item]);
      centroidBounds.extend(centroids[item]);
    }
    for (int a = 0; a < 3; ++a)
    {
      bvh.m_Nodes[index].lower[a] = Down(bounds.min()[a]);
      bvh.m_Nodes[index].upper[a] = Up(bounds.max()[a]);
    }
    const int count = end - begin;
    const auto leaf = [&]()
    {
      bvh.m_Nodes[index].index = static_cast<std::uint32_t>(begin);
      bvh.m_Nodes[index].count = static_cast<std::uint32_t>(count);
      return index;
    };
    if (count <= static_cast<int>(maximumLeafSize) || depth >= MaximumDepth)
    {
      return leaf();
    }

    // Binned SAH: cost of a split ∝ area(left)·n(left) + area(right)·n(right); of a leaf ∝ area·n,
    // plus one traversal step (taken as the cost of one item test) for the split.
    double bestCost = std::numeric_limits<double>::infinity();
    int bestAxis = -1;
    int bestBin = 0;
    const Eigen::Vector3d extent = centroidBounds.sizes();
    for (int a = 0; a < 3; ++a)
    {
      if (!(extent[a] > 0))
      {
        continue;
      }
      Eigen::AlignedBox3d binBox[Bins];
      int binCount[Bins] = {};
      const double scale = Bins / extent[a];
      for (int i = begin; i < end; ++i)
      {
        const int item = items[i];
        const int b = std::min(Bins - 1, static_cast<int>((centroids[item][a] - centroidBounds.min()[a]) * scale));
        ++binCount[b];
        binBox[b].extend(boxes[item]);
      }
      double rightArea[Bins];
      int rightCount[Bins];
      Eigen::AlignedBox3d accumulated;
      int n = 0;
      for (int b = Bins - 1; b > 0; --b)
      {
        accumulated.extend(binBox[b]);
        n += binCount[b];
        rightArea[b] = HalfArea(accumulated);
        rightCount[b] = n;
      }
      accumulated.setEmpty();
      n = 0;
      for (int b = 0; b + 1 < Bins; ++b)
      {
        accumulated.extend(binBox[b]);
        n += binCount[b];
        if (n == 0 || rightCount[b + 1] == 0)
        {
          continue;
        }
        const double cost = HalfArea(accumulated) * n + rightArea[b + 1] * rightCount[b + 1];
        if (cost < bestCost)
        {
          bestCost = cost;
          bestAxis = a;
          bestBin = b;
        }
      }
    }
    const double area = HalfArea(bounds);
    const double leafCost = area * count;
    if (bestAxis < 0 && count <= 4 * static_cast<int>(maximumLeafSize))
    {
      return leaf(); // all centroids coincide: nothing can separate them
    }
    if (bestAxis >= 0 && bestCost + area >= leafCost && count <= 4 * static_cast<int>(maximumLeafSize))
    {
      return leaf();
    }

    int middle = begin;
    if (bestAxis >= 0)
    {
      const double scale = Bins / extent[bestAxis];
      const double origin = centroidBounds.min()[bestAxis];
      middle = static_cast<int>(
        std::stable_partition(
          items.begin() + begin,
          items.begin() + end,
          [&](int item)
          { return std::min(Bins - 1, static_cast<int>((centroids[item][bestAxis] - origin) * scale)) <= bestBin; }) -
        items.begin());
    }
    if (middle == begin || middle == end)
    {
      // Median split on the longest centroid axis, ties broken by item index (deterministic).
      Eigen::Index axis = 0;
      extent.maxCoeff(&axis);
      middle = begin + count / 2;
      std::nth_element(items.begin() + begin,
                       items.begin() + middle,
                       items.begin() + end,
                       [&](int x, int y)
                       {
                         const double cx = centroids[x][axis];
                         const double cy = centroids[y][axis];
                         return cx < cy || (cx == cy && x < y);
                       });
    }
    Node(begin, middle, depth + 1);
    const std::uint32_t right = Node(middle, end, depth + 1);
    bvh.m_Nodes[index].index = right;
    bvh.m_Nodes[index].count = 0;
    return index;
  }
};

SectionBvh::SectionBvh(const std::vector<Eigen::AlignedBox3d> & boxes, unsigned maximumLeafSize)
{
  if (maximumLeafSize == 0)
  {
    throw std::invalid_argument("the maximum leaf size of a BVH must be at least 1");
  }
  if (boxes.empty())
  {
    return;
  }
  if (boxes.size() >= std::numeric_limits<std::uint32_t>::max() / 2)
  {
    throw std::invalid_argument("too many boxes for one BVH");
  }
  Build build { boxes, {}, {}, maximumLeafSize, *this };
  build.centroids.reserve(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i)
  {
    if (boxes[i].isEmpty() || !boxes[i].min().allFinite() || !boxes[i].max().allFinite())
    {
      throw std::invalid_argument("BVH box " + std::to_string(i) + " is empty or not finite");
    }
    build.centroids.emplace_back(boxes[i].center());
    build.items.push_back(static_cast<int>(i));
  }
  m_Nodes.reserve(2 * boxes.size());
  build.Node(0, static_cast<int>(boxes.size()), 0);
  m_Nodes.shrink_to_fit();
  m_Entries.reserve(boxes.size());
  for (int item : build.items)
  {
    Node e;
    for (int a = 0; a < 3; ++a)
    {
      e.lower[a] = Down(boxes[item].min()[a]);
      e.upper[a] = Up(boxes[item].max()[a]);
    }
    e.index = static_cast<std::uint32_t>(item);
    e.count = 1;
    m_Entries.push_back(e);
  }
}

namespace
{
std::vector<Eigen::AlignedBox3d>
SectionBoxes(const std::vector<Section> & sections)
{
  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(sections.size());
  for (const Section & s : sections)
  {
    boxes.push_back(s.Bounds());
  }
  return boxes;
}
} // namespace

SectionBvh::SectionBvh(const std::vector<Section> & sections, unsigned maximumLeafSize)
  : SectionBvh(SectionBoxes(sections), maximumLeafSize)
{
}

std::vector<int>
SectionBvh::Intersect(const Eigen::Vector3d & origin, const Eigen::Vector3d & direction, double tMin, double tMax) const
{
  std::vector<int> items;
  Traverse(BvhRay(origin, direction, tMin, tMax), [&](int item) { items.push_back(item); });
  std::sort(items.begin(), items.end());
  return items;
}

} // namespace vdrr
