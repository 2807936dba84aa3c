// Scene set-up, progressive rendering and a strict image comparison shared by the rendering
// tests of vtkSparseGridRayCastMapper.
#ifndef SparseGridRenderingTestUtilities_h
#define SparseGridRenderingTestUtilities_h

#include "vtkActor.h"
#include "vtkAlgorithm.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOutlineFilter.h"
#include "vtkPNGReader.h"
#include "vtkPNGWriter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkSparseGridRayCastMapper.h"
#include "vtkTesting.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"
#include <vtksys/SystemTools.hxx>

#include <algorithm>
#include <cstdlib>
#include <initializer_list>
#include <iostream>
#include <string>

namespace SparseGridTest
{
/// ParaView's cool-to-warm colours over [start, end]; opacity 0 up to start, rising linearly to
/// 0.9 at end.
inline vtkSmartPointer<vtkVolumeProperty> MakeProperty(double start, double end)
{
  vtkNew<vtkColorTransferFunction> colors;
  const double map[5][4] = { { 0.0, 0.23, 0.30, 0.75 }, { 0.35, 0.40, 0.60, 0.98 },
    { 0.5, 0.87, 0.87, 0.87 }, { 0.75, 0.96, 0.60, 0.48 }, { 1.0, 0.71, 0.02, 0.15 } };
  for (const auto& point : map)
  {
    colors->AddRGBPoint(start + point[0] * (end - start), point[1], point[2], point[3]);
  }
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(start, 0.0);
  opacity->AddPoint(end, 0.9);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(colors);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.05);
  property->SetInterpolationTypeToLinear();
  return property;
}

/// Adds a renderer over `viewport` of `window` that shows the sparse grid image of `source`
/// through `mapper` inside its outline (opaque geometry, where rays stop), seen from 30 degrees
/// azimuth and 20 degrees elevation.
inline void AddScene(vtkRenderWindow* window, const double viewport[4], vtkAlgorithm* source,
  vtkSparseGridRayCastMapper* mapper, vtkVolumeProperty* property)
{
  mapper->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkOutlineFilter> outline;
  outline->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkPolyDataMapper> outlineMapper;
  outlineMapper->SetInputConnection(outline->GetOutputPort());
  vtkNew<vtkActor> outlineActor;
  outlineActor->SetMapper(outlineMapper);
  outlineActor->GetProperty()->SetColor(0.9, 0.9, 0.9);

  vtkNew<vtkRenderer> renderer;
  renderer->SetViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  renderer->SetBackground(0.08, 0.08, 0.1);
  renderer->AddVolume(volume);
  renderer->AddActor(outlineActor);
  window->AddRenderer(renderer);

  source->Update();
  double bounds[6];
  vtkImageData::SafeDownCast(source->GetOutputDataObject(0))->GetBounds(bounds);
  renderer->ResetCamera(bounds);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->Azimuth(30.0);
  camera->Elevation(20.0);
  camera->OrthogonalizeViewUp();
  renderer->ResetCameraClippingRange(bounds);
}

/// A window of the given size for the ray caster: no multisampling, whose resolved colours and
/// depths would disagree at edges, where rays stop at the geometry's depth.
inline vtkSmartPointer<vtkRenderWindow> MakeWindow(int width, int height)
{
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetMultiSamples(0);
  window->SetSize(width, height);
  return window;
}

/// Renders `window` until none of `mappers` refines any more (each Render() adds one pass of
/// every mapper); returns the number of Render() calls.
inline int RenderToCompletion(
  vtkRenderWindow* window, std::initializer_list<vtkSparseGridRayCastMapper*> mappers)
{
  int renders = 0;
  bool refining = true;
  while (refining)
  {
    window->Render();
    ++renders;
    refining = std::any_of(mappers.begin(), mappers.end(),
      [](vtkSparseGridRayCastMapper* mapper) { return mapper->IsRefining(); });
  }
  return renders;
}

/// vtkRegressionTestImage, then what VTK 9.2's comparison lacks, as it forgives differences of
/// up to 105 levels per pixel: the image fails when more than 0.5 % of its pixels differ from
/// the baseline by more than 2 levels (another CPU's rounding) or any pixel by more than 64.
/// A failed image is written to the test's temporary directory as VTK does (-T, named as the
/// baseline). Returns vtkTesting::PASSED, FAILED or (no baseline given) NOT_RUN.
inline int RegressionTestImage(int argc, char* argv[], vtkRenderWindow* window)
{
  const int result = vtkRegressionTestImage(window);
  if (result != vtkTesting::PASSED)
  {
    return result;
  }
  vtkNew<vtkTesting> testing;
  testing->AddArguments(argc, argv);
  vtkNew<vtkPNGReader> baseline;
  baseline->SetFileName(testing->GetValidImageFileName());
  baseline->Update();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  grab->Update();
  vtkDataArray* expected = baseline->GetOutput()->GetPointData()->GetScalars();
  vtkDataArray* actual = grab->GetOutput()->GetPointData()->GetScalars();
  if (expected->GetNumberOfTuples() != actual->GetNumberOfTuples())
  {
    std::cerr << "The image has " << actual->GetNumberOfTuples() << " pixels, its baseline "
              << expected->GetNumberOfTuples() << "\n";
    return vtkTesting::FAILED;
  }
  vtkIdType differing = 0;
  double largest = 0.0;
  for (vtkIdType pixel = 0; pixel < actual->GetNumberOfTuples(); ++pixel)
  {
    double difference = 0.0;
    for (int channel = 0; channel < 3; ++channel)
    {
      difference = std::max(difference,
        std::abs(actual->GetComponent(pixel, channel) - expected->GetComponent(pixel, channel)));
    }
    differing += difference > 2.0 ? 1 : 0;
    largest = std::max(largest, difference);
  }
  if (differing > 0.005 * actual->GetNumberOfTuples() || largest > 64.0)
  {
    const std::string image = std::string(testing->GetTempDirectory()) + "/" +
      vtksys::SystemTools::GetFilenameName(testing->GetValidImageFileName());
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(image.c_str());
    writer->SetInputConnection(grab->GetOutputPort());
    writer->Write();
    std::cerr << differing << " pixels differ from the baseline by more than 2 levels, the most by "
              << largest << "; the image is " << image << "\n";
    return vtkTesting::FAILED;
  }
  return vtkTesting::PASSED;
}
} // namespace SparseGridTest

#endif
