// Tests vtkImageDataToSparseGrid on a trilinear function, which the input's trilinear samples
// and a sparse grid with boundary hats (their level-0 subspace spans the trilinear functions)
// both represent exactly: probed anywhere, the grid must give the function back to rounding.
// Without boundary hats the grid vanishes on the faces and must not.

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkImageDataToSparseGrid.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSparseGridImage.h"
#include "vtkSparseGridProbe.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace
{
double Trilinear(double x, double y, double z)
{
  return 0.5 + 2.0 * x - 1.5 * y + 0.75 * z + 0.8 * x * y - 1.1 * y * z + 0.3 * x * z +
    2.5 * x * y * z;
}

// Largest |probe - Trilinear| over points spread through (and on the faces of) the input's box.
double LargestError(vtkImageDataToSparseGrid* convert, const double bounds[6])
{
  vtkNew<vtkImageData> points;
  const int count = 11;
  points->SetDimensions(count, count, count);
  points->SetOrigin(bounds[0], bounds[2], bounds[4]);
  points->SetSpacing((bounds[1] - bounds[0]) / (count - 1), (bounds[3] - bounds[2]) / (count - 1),
    (bounds[5] - bounds[4]) / (count - 1));
  vtkNew<vtkSparseGridProbe> probe;
  probe->SetSourceConnection(convert->GetOutputPort());
  probe->SetInputData(points);
  probe->Update();
  vtkDataArray* values = probe->GetOutput()->GetPointData()->GetScalars();
  double largest = 0.0;
  for (vtkIdType k = 0; k < points->GetNumberOfPoints(); ++k)
  {
    double p[3];
    points->GetPoint(k, p);
    largest = std::max(largest, std::abs(values->GetTuple1(k) - Trilinear(p[0], p[1], p[2])));
  }
  return largest;
}
} // namespace

int TestImageDataToSparseGrid(int, char*[])
{
  // An anisotropic volume away from the origin.
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(13, 7, 5);
  volume->SetOrigin(0.5, -2.0, 1.0);
  volume->SetSpacing(0.25, 0.5, 0.375);
  vtkNew<vtkDoubleArray> samples;
  samples->SetName("trilinear");
  samples->SetNumberOfTuples(volume->GetNumberOfPoints());
  for (vtkIdType k = 0; k < volume->GetNumberOfPoints(); ++k)
  {
    double p[3];
    volume->GetPoint(k, p);
    samples->SetValue(k, Trilinear(p[0], p[1], p[2]));
  }
  volume->GetPointData()->SetScalars(samples);
  double bounds[6];
  volume->GetBounds(bounds);

  vtkNew<vtkImageDataToSparseGrid> convert;
  convert->SetInputData(volume);
  convert->SetLevel(4);
  convert->Update();
  vtkImageData* image = convert->GetOutput();
  double gridBounds[6];
  if (!vtkSparseGridImage::GetBounds(image, gridBounds) ||
    !std::equal(bounds, bounds + 6, gridBounds) || vtkSparseGridImage::GetLevel(image) != 4 ||
    vtkSparseGridImage::GetValueName(image) != "trilinear")
  {
    std::cerr << "The sparse grid does not span the input's bounds at level 4 with its name\n";
    return EXIT_FAILURE;
  }

  const double error = LargestError(convert, bounds);
  if (error > 1e-12)
  {
    std::cerr << "With boundary hats the trilinear function is off by " << error << "\n";
    return EXIT_FAILURE;
  }
  convert->BoundaryOff();
  const double forcedError = LargestError(convert, bounds);
  if (forcedError < 0.5)
  {
    std::cerr << "Without boundary hats the grid should vanish on the faces, but the error is only "
              << forcedError << "\n";
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
