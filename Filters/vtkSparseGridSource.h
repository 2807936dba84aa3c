/**
 * @class   vtkSparseGridSource
 * @brief   a built-in scene as a level-n sparse grid image
 *
 * Scenes (sgScenes.h documents their formulas), all on the world box [-1, 1]^3:
 * marschner-lobb (Frequency, Alpha), galaxy (Seed, NumberOfBlobs), orbital (OrbitalScale),
 * step-sphere (Radius) and hdr (Decades). The output is a sparse grid image (vtkSparseGridImage)
 * holding the whole grid on every request and every MPI rank: the grid is replicated, a piece
 * request still gets all of it. Bad parameters fail the request with an error.
 *
 * @sa vtkSparseGridImage vtkSparseGridReader
 */
#ifndef vtkSparseGridSource_h
#define vtkSparseGridSource_h

#include "SparseGridFiltersModule.h" // For export macro
#include "vtkImageAlgorithm.h"

#ifndef __VTK_WRAP__
#include "sgSparseGrid.h" // For sparsegrid::SparseGrid
#include <memory>         // For the grid built with the information
#endif

class SPARSEGRIDFILTERS_EXPORT vtkSparseGridSource : public vtkImageAlgorithm
{
public:
  static vtkSparseGridSource* New();
  vtkTypeMacro(vtkSparseGridSource, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Scenes
  {
    MARSCHNER_LOBB = 0,
    GALAXY,
    ORBITAL,
    STEP_SPHERE,
    HDR,
    POINT_SOURCE
  };

  ///@{
  /// Which scene. Default: MARSCHNER_LOBB.
  vtkSetClampMacro(Scene, int, MARSCHNER_LOBB, POINT_SOURCE);
  vtkGetMacro(Scene, int);
  ///@}

  ///@{
  /// The scene by its command-line name (marschner-lobb, galaxy, orbital, step-sphere, hdr,
  /// point-source).
  /// SetSceneName returns false, and reports an error, for an unknown name.
  bool SetSceneName(const char* name);
  const char* GetSceneName();
  ///@}

  ///@{
  /// Sparse grid level n (finest mesh 2^-n). Default: 8. Levels outside 1..30, or grids that do
  /// not fit in memory, fail the request.
  vtkSetMacro(Level, int);
  vtkGetMacro(Level, int);
  ///@}

  ///@{
  /// Whether the grid has boundary hats. Default: on (the scenes do not vanish on the box).
  vtkSetMacro(Boundary, bool);
  vtkGetMacro(Boundary, bool);
  vtkBooleanMacro(Boundary, bool);
  ///@}

  ///@{
  /// marschner-lobb: fM (default 6) and alpha (default 0.25).
  vtkSetMacro(Frequency, double);
  vtkGetMacro(Frequency, double);
  vtkSetMacro(Alpha, double);
  vtkGetMacro(Alpha, double);
  ///@}

  ///@{
  /// galaxy: random seed (default 1) and number of Gaussians (default 64).
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);
  vtkSetMacro(NumberOfBlobs, int);
  vtkGetMacro(NumberOfBlobs, int);
  ///@}

  ///@{
  /// orbital: half the box width in Bohr radii (default 20).
  vtkSetMacro(OrbitalScale, double);
  vtkGetMacro(OrbitalScale, double);
  ///@}

  ///@{
  /// step-sphere: radius (default 0.6).
  vtkSetMacro(Radius, double);
  vtkGetMacro(Radius, double);
  ///@}

  ///@{
  /// hdr: values span 10^-Decades .. 10^Decades (default 6).
  vtkSetMacro(Decades, double);
  vtkGetMacro(Decades, double);
  ///@}

  ///@{
  /// point-source: the Gaussian's standard deviation (default 0.001).
  vtkSetMacro(Width, double);
  vtkGetMacro(Width, double);
  ///@}

  ///@{
  /// Adaptive: refine the level-n grid (surplus refinement, sgRefine.h) round after round until no
  /// surplus exceeds RefinementThreshold (default 1e-3) or the next round would pass
  /// MaximumNumberOfPoints (default 200000). The output is then an adaptive grid. Default: off.
  vtkSetMacro(Adaptive, bool);
  vtkGetMacro(Adaptive, bool);
  vtkBooleanMacro(Adaptive, bool);
  vtkSetMacro(RefinementThreshold, double);
  vtkGetMacro(RefinementThreshold, double);
  vtkSetMacro(MaximumNumberOfPoints, vtkIdType);
  vtkGetMacro(MaximumNumberOfPoints, vtkIdType);
  ///@}

  ///@{
  /// Threads for hierarchization (0: all cores). Default: 0.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

protected:
  vtkSparseGridSource();
  ~vtkSparseGridSource() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Scene = MARSCHNER_LOBB;
  int Level = 8;
  bool Boundary = true;
  double Frequency = 6.0;
  double Alpha = 0.25;
  int Seed = 1;
  int NumberOfBlobs = 64;
  double OrbitalScale = 20.0;
  double Radius = 0.6;
  double Decades = 6.0;
  double Width = 0.001;
  bool Adaptive = false;
  double RefinementThreshold = 1e-3;
  vtkIdType MaximumNumberOfPoints = 200000;
  int NumberOfThreads = 0;

#ifndef __VTK_WRAP__
  /// The grid the properties ask for. An adaptive one is built for RequestInformation (its extent
  /// follows its finest level) and handed to RequestData.
  sparsegrid::SparseGrid Build() const;
  std::shared_ptr<sparsegrid::SparseGrid> GridOfInformation;
#endif

private:
  vtkSparseGridSource(const vtkSparseGridSource&) = delete;
  void operator=(const vtkSparseGridSource&) = delete;
};

#endif
