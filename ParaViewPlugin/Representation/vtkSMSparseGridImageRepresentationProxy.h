/**
 * @class   vtkSMSparseGridImageRepresentationProxy
 * @brief   client-side proxy of the sparse grid image representation: a look that shows the data
 *
 * ParaView picks a colour array and a colour map by itself only for its own Volume and Slice
 * types; any other type starts as "Solid Color". A Sparse Grid Volume in a solid colour hides the
 * data, so choosing the Sparse Grid Volume type (the producers' default, or by hand) colours by
 * the grid's value, as choosing Volume colours by a point array:
 *
 * - Color By becomes the value array (vtkSparseGridImage: named after the value) and the
 *   value's colour map and opacity function come from ParaView's transfer function manager, so
 *   the Color Map Editor, presets, the legend and "Rescale to data range" work as for any array.
 * - When the value's colour map and opacity function are new (the opacity still ParaView's
 *   default ramp, the colour map never rescaled nor locked), both are fitted to the data: the
 * colour map to the nodal value range, the opacity to the value distribution of a sample of the
 * grid (sgLook.h BalancedOpacityPoints: transparent below the median, translucent on average, for
 *   any level). A state file, a trace or a user's own map is never overwritten.
 *
 * Everything comes from the producer's data information (field arrays of the sparse grid image),
 * so it works the same in the built-in session and against any number of server ranks.
 *
 * @sa vtkSparseGridImageRepresentation vtkSMPVRepresentationProxy
 */
#ifndef vtkSMSparseGridImageRepresentationProxy_h
#define vtkSMSparseGridImageRepresentationProxy_h

#include "SparseGridRepresentationModule.h" // For export macro
#include "vtkSMPVRepresentationProxy.h"

class vtkPVDataInformation;

class SPARSEGRIDREPRESENTATION_EXPORT vtkSMSparseGridImageRepresentationProxy
  : public vtkSMPVRepresentationProxy
{
public:
  static vtkSMSparseGridImageRepresentationProxy* New();
  vtkTypeMacro(vtkSMSparseGridImageRepresentationProxy, vtkSMPVRepresentationProxy);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// As the superclass; choosing "Sparse Grid Volume" while not coloured by an array colours by
  /// the grid's value (ColorByValue).
  bool SetRepresentationType(const char* type) override;

  /// The representation type that volume renders the grid.
  static const char* GetVolumeTypeName() { return "Sparse Grid Volume"; }

protected:
  vtkSMSparseGridImageRepresentationProxy() = default;
  ~vtkSMSparseGridImageRepresentationProxy() override = default;

  /// Colours by the value array of the input's sparse grid and fits untouched transfer
  /// functions to the data. False when the input carries no sparse grid.
  bool ColorByValue();

  /// Gives the value's colour map the nodal range and its opacity function the balanced default
  /// (BalancedOpacityPoints) for the current unit distance.
  void FitTransferFunctions(vtkPVDataInformation* information, const char* valueArray);

private:
  vtkSMSparseGridImageRepresentationProxy(const vtkSMSparseGridImageRepresentationProxy&) = delete;
  void operator=(const vtkSMSparseGridImageRepresentationProxy&) = delete;
};

#endif
