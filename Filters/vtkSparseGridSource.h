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
    HDR
  };

  ///@{
  /// Which scene. Default: MARSCHNER_LOBB.
  vtkSetClampMacro(Scene, int, MARSCHNER_LOBB, HDR);
  vtkGetMacro(Scene, int);
  ///@}

  ///@{
  /// The scene by its command-line name (marschner-lobb, galaxy, orbital, step-sphere, hdr).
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
  int NumberOfThreads = 0;

private:
  vtkSparseGridSource(const vtkSparseGridSource&) = delete;
  void operator=(const vtkSparseGridSource&) = delete;
};

#endif
