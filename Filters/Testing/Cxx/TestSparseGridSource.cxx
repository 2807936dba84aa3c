// Tests vtkSparseGridSource through vtkSparseGridProbe: the output's geometry and point count
// against independent counts, the interpolant against the scene's closed form at the grid's
// nodes, and the level-of-detail bound of the probe.

#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSparseGridImage.h"
#include "vtkSparseGridProbe.h"
#include "vtkSparseGridSource.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace
{
constexpr int Level = 6;

// The Marschner-Lobb signal with the source's default parameters (fM = 6, alpha = 0.25).
double MarschnerLobb(double x, double y, double z)
{
  const double frequency = 6.0;
  const double alpha = 0.25;
  const double r = std::sqrt(x * x + y * y);
  const double rho = std::cos(2.0 * vtkMath::Pi() * frequency * std::cos(vtkMath::Pi() * r / 2.0));
  return (1.0 - std::sin(vtkMath::Pi() * z / 2.0) + alpha * (1.0 + rho)) / (2.0 * (1.0 + alpha));
}

// Points of a regular sparse grid, counted subspace by subspace: subspace (l1, l2, l3) has
// 2^(l-1) points per axis of level l >= 1 and the two boundary hats for level 0, which counts as
// level 1 in the sum l1 + l2 + l3 <= level + 2.
vtkIdType CountPoints(int level, bool boundary)
{
  auto perAxis = [](int l) { return l == 0 ? vtkIdType(2) : vtkIdType(1) << (l - 1); };
  vtkIdType count = 0;
  for (int l1 = boundary ? 0 : 1; l1 <= level; ++l1)
  {
    for (int l2 = boundary ? 0 : 1; l2 <= level; ++l2)
    {
      for (int l3 = boundary ? 0 : 1; l3 <= level; ++l3)
      {
        if (std::max(l1, 1) + std::max(l2, 1) + std::max(l3, 1) <= level + 2)
        {
          count += perAxis(l1) * perAxis(l2) * perAxis(l3);
        }
      }
    }
  }
  return count;
}

bool CheckGeometry(vtkSparseGridSource* source, bool boundary)
{
  source->SetBoundary(boundary);
  source->Update();
  vtkImageData* image = source->GetOutput();
  const int cells = 1 << Level;
  int extent[6];
  image->GetExtent(extent);
  double bounds[6];
  image->GetBounds(bounds);
  for (int axis = 0; axis < 3; ++axis)
  {
    if (extent[2 * axis] != 0 || extent[2 * axis + 1] != cells || bounds[2 * axis] != -1.0 ||
      bounds[2 * axis + 1] != 1.0)
    {
      std::cerr << "Axis " << axis << ": extent " << extent[2 * axis] << ".."
                << extent[2 * axis + 1] << ", bounds " << bounds[2 * axis] << ".."
                << bounds[2 * axis + 1] << "; expected 0.." << cells << " and -1..1\n";
      return false;
    }
  }
  // The closed form of the point count without boundary, and the count subspace by subspace.
  const vtkIdType closedForm = (vtkIdType(1) << (Level - 1)) * (Level * Level - Level + 2) - 1;
  const vtkIdType expected = boundary ? CountPoints(Level, true) : closedForm;
  if (!boundary && CountPoints(Level, false) != expected)
  {
    std::cerr << "The two point counts disagree: " << CountPoints(Level, false) << " and "
              << expected << "\n";
    return false;
  }
  if (!vtkSparseGridImage::IsSparseGridImage(image) ||
    vtkSparseGridImage::GetLevel(image) != Level ||
    vtkSparseGridImage::GetBoundary(image) != (boundary ? 1 : 0) ||
    vtkSparseGridImage::GetNumberOfCoefficients(image) != expected ||
    image->GetPointData()->GetNumberOfArrays() != 0)
  {
    std::cerr << "Boundary " << boundary << ": level " << vtkSparseGridImage::GetLevel(image)
              << ", " << vtkSparseGridImage::GetNumberOfCoefficients(image)
              << " coefficients (expected " << expected << "), "
              << image->GetPointData()->GetNumberOfArrays() << " point arrays\n";
    return false;
  }
  return true;
}

// A line of `count` points along `axis` through the centre of the box, from -1 + offset with
// spacing `step`.
vtkNew<vtkImageData> MakeLine(int axis, int count, double offset, double step)
{
  vtkNew<vtkImageData> line;
  int dimensions[3] = { 1, 1, 1 };
  dimensions[axis] = count;
  double origin[3] = { 0.0, 0.0, 0.0 };
  origin[axis] = -1.0 + offset;
  double spacing[3] = { 1.0, 1.0, 1.0 };
  spacing[axis] = step;
  line->SetDimensions(dimensions);
  line->SetOrigin(origin);
  line->SetSpacing(spacing);
  return line;
}

// The centre lines are lines of nodes: the grid holds the subspaces (Level, 1, 1) and their
// permutations, whose nodes along one axis have the centre as their other coordinates. So the
// interpolant equals the scene at these nodes, and is linear in between (its restriction to the
// line is piecewise linear with breaks at the nodes only).
bool CheckCentreLines(vtkSparseGridSource* source)
{
  const int cells = 1 << Level;
  const double step = 2.0 / cells;
  const double tolerance = 1e-12;
  for (int axis = 0; axis < 3; ++axis)
  {
    vtkNew<vtkSparseGridProbe> probe;
    probe->SetSourceConnection(source->GetOutputPort());
    probe->SetInputData(MakeLine(axis, cells + 1, 0.0, step));
    probe->Update();
    vtkDataSet* nodes = probe->GetOutput();
    vtkDataArray* nodeValues = nodes->GetPointData()->GetScalars();

    vtkNew<vtkSparseGridProbe> midProbe;
    midProbe->SetSourceConnection(source->GetOutputPort());
    midProbe->SetInputData(MakeLine(axis, cells, step / 2.0, step));
    midProbe->Update();
    vtkDataArray* midValues = midProbe->GetOutput()->GetPointData()->GetScalars();
    if (!nodeValues || nodeValues->GetNumberOfTuples() != cells + 1 || !midValues ||
      midValues->GetNumberOfTuples() != cells)
    {
      std::cerr << "Axis " << axis << ": the probe returned no values or the wrong number\n";
      return false;
    }
    for (vtkIdType k = 0; k <= cells; ++k)
    {
      double p[3];
      nodes->GetPoint(k, p);
      const double expected = MarschnerLobb(p[0], p[1], p[2]);
      if (std::abs(nodeValues->GetTuple1(k) - expected) > tolerance)
      {
        std::cerr << "Node (" << p[0] << ", " << p[1] << ", " << p[2]
                  << "): " << nodeValues->GetTuple1(k) << ", the scene is " << expected << "\n";
        return false;
      }
      if (k < cells)
      {
        const double linear = (nodeValues->GetTuple1(k) + nodeValues->GetTuple1(k + 1)) / 2.0;
        if (std::abs(midValues->GetTuple1(k) - linear) > tolerance)
        {
          std::cerr << "Axis " << axis << ", between nodes " << k << " and " << k + 1 << ": "
                    << midValues->GetTuple1(k) << ", linear interpolation gives " << linear << "\n";
          return false;
        }
      }
    }
  }
  return true;
}

// Epsilon drops subspaces while the sum of their largest surpluses stays within it: every value
// moves by at most Epsilon, and some move.
bool CheckEpsilon(vtkSparseGridSource* source)
{
  vtkNew<vtkImageData> region;
  region->SetDimensions(9, 9, 9);
  region->SetOrigin(-0.93, -0.87, -0.91);
  region->SetSpacing(0.2213, 0.2137, 0.2251);
  const double epsilon = 0.01;
  vtkNew<vtkSparseGridProbe> exact;
  exact->SetSourceConnection(source->GetOutputPort());
  exact->SetInputData(region);
  vtkNew<vtkSparseGridProbe> coarse;
  coarse->SetSourceConnection(source->GetOutputPort());
  coarse->SetInputData(region);
  coarse->SetEpsilon(epsilon);
  exact->Update();
  coarse->Update();
  vtkDataArray* exactValues = exact->GetOutput()->GetPointData()->GetScalars();
  vtkDataArray* coarseValues = coarse->GetOutput()->GetPointData()->GetScalars();
  double largest = 0.0;
  for (vtkIdType k = 0; k < region->GetNumberOfPoints(); ++k)
  {
    largest = std::max(largest, std::abs(exactValues->GetTuple1(k) - coarseValues->GetTuple1(k)));
  }
  if (largest > epsilon || largest == 0.0)
  {
    std::cerr << "Epsilon " << epsilon << " changed the values by up to " << largest << "\n";
    return false;
  }
  return true;
}

// Outside the bounds the probe gives 0 and marks the point invalid; inside, valid.
bool CheckMask(vtkSparseGridSource* source)
{
  vtkNew<vtkSparseGridProbe> probe;
  probe->SetSourceConnection(source->GetOutputPort());
  probe->SetInputData(MakeLine(0, 3, -0.5, 1.5)); // x = -1.5, 0, 1.5
  probe->Update();
  vtkPointData* data = probe->GetOutput()->GetPointData();
  vtkDataArray* mask = data->GetArray("vtkValidPointMask");
  vtkDataArray* values = data->GetScalars();
  if (!mask || mask->GetTuple1(0) != 0 || mask->GetTuple1(1) != 1 || mask->GetTuple1(2) != 0 ||
    values->GetTuple1(0) != 0 || values->GetTuple1(2) != 0)
  {
    std::cerr << "Probing outside the bounds did not give an invalid 0\n";
    return false;
  }
  return true;
}
} // namespace

int TestSparseGridSource(int, char*[])
{
  vtkNew<vtkSparseGridSource> source;
  source->SetScene(vtkSparseGridSource::MARSCHNER_LOBB);
  source->SetLevel(Level);
  bool ok = CheckGeometry(source, false) && CheckGeometry(source, true);
  ok = ok && CheckCentreLines(source) && CheckEpsilon(source) && CheckMask(source);
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
