/**
 * @class   vtkSparseGridImageRepresentation
 * @brief   the render view's representation of sparse grid images: never expands the grid
 *
 * ParaView shows an image with a composite representation whose types (Surface, Points,
 * Wireframe, Slice, Volume, ...) read the image's points. A sparse grid image's extent is the
 * equivalent full grid, up to (2^20 + 1)^3 points at level 20, and it has no point arrays, so
 * those types would try to allocate its surface or slices (10^12 points and more) or draw nothing.
 * This composite keeps only the types that never expand it, Outline and Sparse Grid Volume: the
 * others are not registered (so they are not offered and never receive the input), and asking for
 * one reports an error naming the size it would expand to and what to use instead (Sparse Grid
 * Volume, Outline, the Sparse Grid Slice filter), and shows the Outline.
 *
 * The producers of sparse grid images (source, readers, Volume To Sparse Grid) choose it through
 * their Representation hint; it is ParaView's UniformGridRepresentation proxy otherwise.
 *
 * @sa vtkSparseGridVolumeRepresentation vtkPVCompositeRepresentation
 */
#ifndef vtkSparseGridImageRepresentation_h
#define vtkSparseGridImageRepresentation_h

#include "SparseGridRepresentationModule.h" // For export macro
#include "vtkPVCompositeRepresentation.h"

#include <string> // For the refusal message

class SPARSEGRIDREPRESENTATION_EXPORT vtkSparseGridImageRepresentation
  : public vtkPVCompositeRepresentation
{
public:
  static vtkSparseGridImageRepresentation* New();
  vtkTypeMacro(vtkSparseGridImageRepresentation, vtkPVCompositeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Registers `repr` under `key` only when the type does not expand the grid (IsAllowed).
  void AddRepresentation(const char* key, vtkPVDataRepresentation* repr) override;

  /// Activates `key` when it is allowed; otherwise reports an error (RefusalMessage) and
  /// activates the Outline. Hides the superclass method, which the server manager calls by name.
  void SetActiveRepresentation(const char* key);

  /// True for the types that never expand a sparse grid image: Outline and Sparse Grid Volume.
  static bool IsAllowed(const char* key);

  /// Why `key` is refused, with the number of points of the input's equivalent full grid when
  /// the input is known.
  std::string RefusalMessage(const char* key);

protected:
  vtkSparseGridImageRepresentation() = default;
  ~vtkSparseGridImageRepresentation() override = default;

private:
  vtkSparseGridImageRepresentation(const vtkSparseGridImageRepresentation&) = delete;
  void operator=(const vtkSparseGridImageRepresentation&) = delete;
};

#endif
