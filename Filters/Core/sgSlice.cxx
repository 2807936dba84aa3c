#include "sgSlice.h"

#include "sgMemory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace sparsegrid
{
namespace
{

double Dot(const Vector3& a, const Vector3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

Vector3 Cross(const Vector3& a, const Vector3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}

Vector3 Normalized(const Vector3& a)
{
  const double length = std::sqrt(Dot(a, a));
  return { a[0] / length, a[1] / length, a[2] / length };
}

/// The unit normal and the in-plane axes U, V with U x V = n (see sgSlice.h).
void PlaneAxes(const Vector3& normal, Vector3& n, Vector3& u, Vector3& v)
{
  if (!std::isfinite(normal[0]) || !std::isfinite(normal[1]) || !std::isfinite(normal[2]) ||
    Dot(normal, normal) == 0.0 || !std::isfinite(Dot(normal, normal)))
  {
    throw std::invalid_argument("the slice normal must be finite and non-zero, got (" +
      std::to_string(normal[0]) + ", " + std::to_string(normal[1]) + ", " +
      std::to_string(normal[2]) + ")");
  }
  for (int k = 0; k < 3; ++k)
  {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    if (normal[a] == 0.0 && normal[b] == 0.0)
    {
      n = { 0.0, 0.0, 0.0 };
      n[k] = normal[k] > 0.0 ? 1.0 : -1.0;
      u = { 0.0, 0.0, 0.0 };
      v = { 0.0, 0.0, 0.0 };
      u[normal[k] > 0.0 ? a : b] = 1.0;
      v[normal[k] > 0.0 ? b : a] = 1.0;
      return;
    }
  }
  n = Normalized(normal);
  int least = 0;
  for (int k = 1; k < 3; ++k)
  {
    if (std::abs(n[k]) < std::abs(n[least]))
    {
      least = k;
    }
  }
  Vector3 e = { 0.0, 0.0, 0.0 };
  e[least] = 1.0;
  u = Normalized(Cross(n, e));
  v = Cross(n, u);
}

double BoxSize(const Bounds& b)
{
  return std::max({ b[1] - b[0], b[3] - b[2], b[5] - b[4] });
}

Vector3 Clamped(Vector3 p, const Bounds& b)
{
  for (int k = 0; k < 3; ++k)
  {
    p[k] = std::min(std::max(p[k], b[2 * k]), b[2 * k + 1]);
  }
  return p;
}

std::vector<Vector3> Polygon(
  const Bounds& bounds, const Vector3& origin, const Vector3& n, const Vector3& u, const Vector3& v)
{
  const double w = Dot(n, origin);
  auto corner = [&](int c) -> Vector3 {
    return { bounds[c & 1], bounds[2 + ((c >> 1) & 1)], bounds[4 + ((c >> 2) & 1)] };
  };
  double distance[8];
  for (int c = 0; c < 8; ++c)
  {
    distance[c] = Dot(n, corner(c)) - w;
  }
  std::vector<Vector3> points;
  for (int c = 0; c < 8; ++c)
  {
    if (distance[c] == 0.0)
    {
      points.push_back(corner(c));
    }
    for (int k = 0; k < 3; ++k)
    {
      const int d = c | (1 << k);
      if (d == c ||
        !((distance[c] < 0.0 && distance[d] > 0.0) || (distance[c] > 0.0 && distance[d] < 0.0)))
      {
        continue;
      }
      // On the edge along axis k: the other coordinates are the box's, exact; solve n.p = w for
      // p[k] (exact for an axis-aligned plane: p[k] = origin[k]).
      Vector3 p = corner(c);
      p[k] = 0.0;
      p[k] = (w - Dot(n, p)) / n[k];
      points.push_back(Clamped(p, bounds));
    }
  }
  // Corners of the box on the plane, or rounding, can repeat a point.
  const double tolerance = 1e-12 * BoxSize(bounds);
  std::vector<Vector3> unique;
  for (const Vector3& p : points)
  {
    const bool seen = std::any_of(unique.begin(), unique.end(),
      [&](const Vector3& q)
      {
        return std::abs(p[0] - q[0]) <= tolerance && std::abs(p[1] - q[1]) <= tolerance &&
          std::abs(p[2] - q[2]) <= tolerance;
      });
    if (!seen)
    {
      unique.push_back(p);
    }
  }
  if (unique.size() < 3)
  {
    return {};
  }
  double cu = 0.0, cv = 0.0;
  for (const Vector3& p : unique)
  {
    cu += Dot(p, u) / unique.size();
    cv += Dot(p, v) / unique.size();
  }
  std::sort(unique.begin(), unique.end(),
    [&](const Vector3& a, const Vector3& b)
    {
      return std::atan2(Dot(a, v) - cv, Dot(a, u) - cu) <
        std::atan2(Dot(b, v) - cv, Dot(b, u) - cu);
    });
  double area = 0.0;
  for (std::size_t i = 0; i < unique.size(); ++i)
  {
    const Vector3& a = unique[i];
    const Vector3& b = unique[(i + 1) % unique.size()];
    area += Dot(a, u) * Dot(b, v) - Dot(b, u) * Dot(a, v);
  }
  if (!(0.5 * area > tolerance * BoxSize(bounds)))
  {
    return {};
  }
  return unique;
}

constexpr std::uint64_t NoKey = ~std::uint64_t(0);

/// A vertex of a clipped cell in plane coordinates; Lattice is its lattice index (-1: a cut), Id
/// its output point (-1: none yet), Key that of a cut shared along a lattice edge (or NoKey).
struct Vertex
{
  double U, V;
  std::int64_t Lattice, Id;
  std::uint64_t Key;
};

/// An edge of the polygon as the half-plane Nu u + Nv v >= C (inward unit normal).
struct HalfPlane
{
  double Nu, Nv, C;
  double Distance(double u, double v) const { return this->Nu * u + this->Nv * v - this->C; }
};

} // namespace

//------------------------------------------------------------------------------
std::vector<Vector3> ClipPlaneToBox(
  const Bounds& bounds, const Vector3& origin, const Vector3& normal)
{
  CheckBounds(bounds);
  if (!std::isfinite(origin[0]) || !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
  {
    throw std::invalid_argument("the slice origin must be finite");
  }
  Vector3 n, u, v;
  PlaneAxes(normal, n, u, v);
  return Polygon(bounds, origin, n, u, v);
}

//------------------------------------------------------------------------------
double SliceMeshBytes(int resolution)
{
  // Per lattice point: xyz, the value, a point id, four connectivity entries and an offset.
  const double points = static_cast<double>(resolution) * resolution;
  return points * (3 * 8 + 8 + 8 + 4 * 8 + 8);
}

//------------------------------------------------------------------------------
SliceMesh MakeSliceMesh(
  const Bounds& bounds, const Vector3& origin, const Vector3& normal, int resolution)
{
  if (resolution < MinSliceResolution || resolution > MaxSliceResolution)
  {
    throw std::invalid_argument("the slice resolution must be within " +
      std::to_string(MinSliceResolution) + ".." + std::to_string(MaxSliceResolution) +
      " points along the longer side, got " + std::to_string(resolution));
  }
  SliceMesh mesh;
  mesh.Polygon = ClipPlaneToBox(bounds, origin, normal);
  PlaneAxes(normal, mesh.Normal, mesh.AxisU, mesh.AxisV);
  if (mesh.Polygon.empty())
  {
    return mesh;
  }
  RequireMemory(SliceMeshBytes(resolution), "a slice of resolution " + std::to_string(resolution));
  const Vector3 &n = mesh.Normal, &au = mesh.AxisU, &av = mesh.AxisV;
  const double w = Dot(n, origin);

  // The polygon in plane coordinates, its bounding rectangle and the lattice over it.
  const std::size_t corners = mesh.Polygon.size();
  std::vector<double> pu(corners), pv(corners);
  for (std::size_t i = 0; i < corners; ++i)
  {
    pu[i] = Dot(mesh.Polygon[i], au);
    pv[i] = Dot(mesh.Polygon[i], av);
  }
  const double umin = *std::min_element(pu.begin(), pu.end());
  const double umax = *std::max_element(pu.begin(), pu.end());
  const double vmin = *std::min_element(pv.begin(), pv.end());
  const double vmax = *std::max_element(pv.begin(), pv.end());
  const double lu = umax - umin, lv = vmax - vmin;
  auto shorter = [resolution](double ratio)
  {
    const double cells = std::ceil((resolution - 1) * ratio - 1e-9);
    return std::min(resolution, std::max(2, static_cast<int>(cells) + 1));
  };
  mesh.PointsU = lu >= lv ? resolution : shorter(lu / lv);
  mesh.PointsV = lu >= lv ? shorter(lv / lu) : resolution;
  const int nu = mesh.PointsU, nv = mesh.PointsV;
  auto latticeU = [&](int i) { return i == nu - 1 ? umax : umin + lu * i / (nu - 1); };
  auto latticeV = [&](int j) { return j == nv - 1 ? vmax : vmin + lv * j / (nv - 1); };

  std::vector<HalfPlane> edges(corners);
  for (std::size_t i = 0; i < corners; ++i)
  {
    const std::size_t next = (i + 1) % corners;
    const double du = pu[next] - pu[i], dv = pv[next] - pv[i];
    const double length = std::hypot(du, dv);
    edges[i] = { -dv / length, du / length, 0.0 };
    edges[i].C = edges[i].Nu * pu[i] + edges[i].Nv * pv[i];
  }
  const double tolerance = 1e-12 * std::max(lu, lv);
  auto inside = [&](double u, double v)
  {
    return std::all_of(edges.begin(), edges.end(),
      [&](const HalfPlane& e) { return e.Distance(u, v) >= -tolerance; });
  };
  auto addPoint = [&](double u, double v)
  {
    Vector3 p;
    for (int k = 0; k < 3; ++k)
    {
      p[k] = u * au[k] + v * av[k] + w * n[k];
    }
    p = Clamped(p, bounds);
    mesh.Points.insert(mesh.Points.end(), p.begin(), p.end());
    return mesh.GetNumberOfPoints() - 1;
  };

  // Lattice points inside the polygon, in row order.
  std::vector<std::int64_t> ids(static_cast<std::size_t>(nu) * nv, -1);
  for (int j = 0; j < nv; ++j)
  {
    for (int i = 0; i < nu; ++i)
    {
      if (inside(latticeU(i), latticeV(j)))
      {
        ids[static_cast<std::size_t>(j) * nu + i] = addPoint(latticeU(i), latticeV(j));
      }
    }
  }

  // Cells: whole quads inside, clipped polygons across the boundary. An intersection of a lattice
  // edge with a polygon edge is keyed by both, so the two cells of that lattice edge share it.
  std::unordered_map<std::uint64_t, std::int64_t> shared;
  std::vector<Vertex> cell, clipped;
  mesh.Offsets.push_back(0);
  for (int j = 0; j + 1 < nv; ++j)
  {
    for (int i = 0; i + 1 < nu; ++i)
    {
      const std::int64_t base = static_cast<std::int64_t>(j) * nu + i;
      const std::int64_t quad[4] = { base, base + 1, base + 1 + nu, base + nu };
      if (ids[quad[0]] >= 0 && ids[quad[1]] >= 0 && ids[quad[2]] >= 0 && ids[quad[3]] >= 0)
      {
        for (std::int64_t corner : quad)
        {
          mesh.Connectivity.push_back(ids[corner]);
        }
        mesh.Offsets.push_back(static_cast<std::int64_t>(mesh.Connectivity.size()));
        continue;
      }
      cell.clear();
      for (std::int64_t corner : quad)
      {
        const int ci = static_cast<int>(corner % nu), cj = static_cast<int>(corner / nu);
        cell.push_back({ latticeU(ci), latticeV(cj), corner, ids[corner], NoKey });
      }
      for (std::size_t e = 0; e < corners && !cell.empty(); ++e)
      {
        clipped.clear();
        for (std::size_t a = 0; a < cell.size(); ++a)
        {
          const Vertex& from = cell[a];
          const Vertex& to = cell[(a + 1) % cell.size()];
          const double sFrom = edges[e].Distance(from.U, from.V);
          const double sTo = edges[e].Distance(to.U, to.V);
          const bool inFrom = sFrom >= -tolerance, inTo = sTo >= -tolerance;
          if (inFrom)
          {
            clipped.push_back(from);
          }
          if (inFrom == inTo)
          {
            continue;
          }
          // Computed from the lattice edge's lower end, so both of its cells get the same point.
          const bool lowFirst = from.Lattice >= 0 && to.Lattice >= 0 && from.Lattice > to.Lattice;
          const Vertex& lo = lowFirst ? to : from;
          const Vertex& hi = lowFirst ? from : to;
          const double sLo = lowFirst ? sTo : sFrom, sHi = lowFirst ? sFrom : sTo;
          const double t = sLo / (sLo - sHi);
          Vertex cut = { lo.U + t * (hi.U - lo.U), lo.V + t * (hi.V - lo.V), -1, -1, NoKey };
          if (from.Lattice >= 0 && to.Lattice >= 0)
          {
            const std::uint64_t direction = hi.Lattice - lo.Lattice == 1 ? 0 : 1;
            cut.Key = (static_cast<std::uint64_t>(lo.Lattice) * 2 + direction) * 8 + e;
          }
          clipped.push_back(cut);
        }
        cell.swap(clipped);
      }
      double area = 0.0;
      for (std::size_t a = 0; a < cell.size(); ++a)
      {
        const Vertex& p = cell[a];
        const Vertex& q = cell[(a + 1) % cell.size()];
        area += p.U * q.V - q.U * p.V;
      }
      if (cell.size() < 3 || !(0.5 * area > tolerance * tolerance))
      {
        continue;
      }
      std::int64_t previous = -1;
      const std::size_t begin = mesh.Connectivity.size();
      for (Vertex& p : cell)
      {
        if (p.Id < 0 && p.Key != NoKey)
        {
          auto found = shared.find(p.Key);
          p.Id = found != shared.end() ? found->second : (shared[p.Key] = addPoint(p.U, p.V));
        }
        else if (p.Id < 0)
        {
          p.Id = addPoint(p.U, p.V);
        }
        if (p.Id != previous)
        {
          mesh.Connectivity.push_back(p.Id);
        }
        previous = p.Id;
      }
      if (mesh.Connectivity.size() - begin > 1 &&
        mesh.Connectivity.back() == mesh.Connectivity[begin])
      {
        mesh.Connectivity.pop_back();
      }
      if (mesh.Connectivity.size() - begin < 3)
      {
        mesh.Connectivity.resize(begin);
        continue;
      }
      mesh.Offsets.push_back(static_cast<std::int64_t>(mesh.Connectivity.size()));
    }
  }
  if (mesh.Offsets.size() == 1)
  {
    mesh.Offsets.clear();
  }
  return mesh;
}

} // namespace sparsegrid
