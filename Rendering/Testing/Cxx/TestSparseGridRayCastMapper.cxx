// Tests vtkSparseGridRayCastMapper's progressive emission-absorption rendering of a built-in
// scene: the passes until completion against the number of rays, then the final image against
// its baseline.

#include "SparseGridRenderingTestUtilities.h"

#include "vtkSparseGridSource.h"

int TestSparseGridRayCastMapper(int argc, char* argv[])
{
  vtkNew<vtkSparseGridSource> source;
  source->SetSceneName("galaxy");
  source->SetLevel(7);
  vtkNew<vtkSparseGridRayCastMapper> mapper;
  mapper->SetRenderMode(vtkSparseGridRayCastMapper::EMISSION_ABSORPTION);
  // 300 x 300 rays in passes of 20000: four full passes and a last one of 10000.
  mapper->SetRaysPerPass(20000);
  auto window = SparseGridTest::MakeWindow(300, 300);
  const double viewport[4] = { 0.0, 0.0, 1.0, 1.0 };
  SparseGridTest::AddScene(
    window, viewport, source, mapper, SparseGridTest::MakeProperty(0.0, 0.9));

  window->Render();
  if (mapper->GetNumberOfPassesDone() != 1 || mapper->GetFractionDone() != 20000.0 / 90000.0 ||
    !mapper->IsRefining())
  {
    std::cerr << "After the first pass: " << mapper->GetNumberOfPassesDone() << " passes, "
              << mapper->GetFractionDone() << " of the rays done\n";
    return EXIT_FAILURE;
  }
  const int renders = 1 + SparseGridTest::RenderToCompletion(window, { mapper });
  if (renders != 5 || mapper->GetNumberOfPassesDone() != 5 || mapper->GetFractionDone() != 1.0)
  {
    std::cerr << "Completed after " << renders << " renders and " << mapper->GetNumberOfPassesDone()
              << " passes with " << mapper->GetFractionDone()
              << " of the rays done; expected 5 passes\n";
    return EXIT_FAILURE;
  }
  const int result = SparseGridTest::RegressionTestImage(argc, argv, window);
  return result == vtkTesting::FAILED ? EXIT_FAILURE : EXIT_SUCCESS;
}
