// Tests vtkSparseGridRayCastMapper's render modes side by side, a renderer each in one window:
// emission-absorption (orbital), maximum intensity (galaxy), X-ray (Marschner-Lobb) and two
// iso-surfaces (step-sphere: a translucent sphere around an opaque cap), each in one pass.

#include "SparseGridRenderingTestUtilities.h"

#include "vtkSparseGridSource.h"

int TestSparseGridRayCastMapperModes(int argc, char* argv[])
{
  auto window = SparseGridTest::MakeWindow(300, 300);
  const char* scenes[4] = { "orbital", "galaxy", "marschner-lobb", "orbital" };
  // Where the opacity starts and reaches its maximum (X-ray and iso-surfaces do not use it).
  const double opacityRanges[4][2] = { { 0.0, 0.5 }, { 0.05, 1.0 }, { 0.0, 1.0 }, { 0.0, 1.0 } };
  const int modes[4] = { vtkSparseGridRayCastMapper::EMISSION_ABSORPTION,
    vtkSparseGridRayCastMapper::MAXIMUM_INTENSITY, vtkSparseGridRayCastMapper::XRAY,
    vtkSparseGridRayCastMapper::ISO_SURFACES };
  vtkNew<vtkSparseGridRayCastMapper> mappers[4];
  for (int k = 0; k < 4; ++k)
  {
    vtkNew<vtkSparseGridSource> source;
    source->SetSceneName(scenes[k]);
    source->SetLevel(6);
    mappers[k]->SetRenderMode(modes[k]);
    const double viewport[4] = { 0.5 * (k % 2), 0.5 * (k / 2), 0.5 * (k % 2) + 0.5,
      0.5 * (k / 2) + 0.5 };
    SparseGridTest::AddScene(window, viewport, source, mappers[k],
      SparseGridTest::MakeProperty(opacityRanges[k][0], opacityRanges[k][1]));
  }
  mappers[2]->SetXRayScale(0.5);
  mappers[3]->AddIsoSurface(0.05, 0.40, 0.60, 0.98, 0.35);
  mappers[3]->AddIsoSurface(0.3, 0.96, 0.60, 0.48, 1.0);

  const int renders =
    SparseGridTest::RenderToCompletion(window, { mappers[0], mappers[1], mappers[2], mappers[3] });
  for (int k = 0; k < 4; ++k)
  {
    if (renders != 1 || mappers[k]->GetFractionDone() != 1.0)
    {
      std::cerr << "Mode " << modes[k] << ": " << mappers[k]->GetFractionDone()
                << " of the rays done after " << renders << " renders; expected all in one\n";
      return EXIT_FAILURE;
    }
  }
  const int result = SparseGridTest::RegressionTestImage(argc, argv, window);
  return result == vtkTesting::FAILED ? EXIT_FAILURE : EXIT_SUCCESS;
}
