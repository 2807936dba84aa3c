#include "vtkSparseGridImage.h"

#include "sgLayout.h"
#include "sgMemory.h"
#include "sgStatistics.h"

#include "vtkAbstractArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkTypeInt64Array.h"
#include "vtkTypeUInt32Array.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <tuple>
#include <utility>

vtkStandardNewMacro(vtkSparseGridImage);

namespace
{
const char* HeaderName = "SparseGridHeader";
const char* CoefficientsName = "SparseGridCoefficients";
const char* ValueNameName = "SparseGridValueName";
const char* QuantilesName = "SparseGridValueQuantiles";
const char* SummaryName = "SparseGridSummary";
const char* SubspacesName = "SparseGridSubspaces";
const char* HatsName = "SparseGridHats";
constexpr int NumberOfQuantiles = 33;
constexpr double LayoutVersion = 1.0;         // a regular grid
constexpr double AdaptiveLayoutVersion = 2.0; // a point set
constexpr int MaxFullGridLevel = 20;

/// The deleter of coefficient buffers that live in a vtkDoubleArray: it holds the array.
struct ArrayKeeper
{
  vtkSmartPointer<vtkDoubleArray> Array;
  void operator()(double*) const {}
};

std::shared_ptr<double> Share(vtkDoubleArray* array)
{
  return std::shared_ptr<double>(array->GetPointer(0), ArrayKeeper{ array });
}

/// The smallest and largest value at the grid's nodes, from one dehierarchized copy (O(N),
/// nothing expanded).
std::pair<double, double> NodalRange(const sparsegrid::SparseGrid& grid)
{
  const sparsegrid::SparseGrid nodal = grid.NodalGrid();
  const double* values = nodal.GetCoefficients();
  const auto [lo, hi] = std::minmax_element(values, values + nodal.GetNumberOfPoints());
  return { *lo, *hi };
}

/// The field arrays of an adaptive grid's layout.
std::pair<vtkSmartPointer<vtkTypeInt64Array>, vtkSmartPointer<vtkTypeUInt32Array>> LayoutArrays(
  const sparsegrid::Layout& layout)
{
  const std::vector<sparsegrid::SubspaceRecord> records = layout.GetRecords();
  const std::vector<sparsegrid::HatNumbers> hats = layout.GetIncompleteHats();
  auto subspaces = vtkSmartPointer<vtkTypeInt64Array>::New();
  subspaces->SetName(SubspacesName);
  subspaces->SetNumberOfComponents(4);
  subspaces->SetNumberOfTuples(static_cast<vtkIdType>(records.size()));
  for (std::size_t r = 0; r < records.size(); ++r)
  {
    const vtkTypeInt64 row[4] = { records[r].Level[0], records[r].Level[1], records[r].Level[2],
      records[r].Count };
    subspaces->SetTypedTuple(static_cast<vtkIdType>(r), row);
  }
  auto numbers = vtkSmartPointer<vtkTypeUInt32Array>::New();
  numbers->SetName(HatsName);
  numbers->SetNumberOfComponents(3);
  numbers->SetNumberOfTuples(static_cast<vtkIdType>(hats.size()));
  if (!hats.empty())
    std::memcpy(numbers->GetPointer(0), hats.data(), 12 * hats.size());
  return { subspaces, numbers };
}

/// The layout those arrays describe (`known`, when the caller has it). Sparse grid images are
/// extracted often (every accessor, every render), so layouts are kept while some grid uses them,
/// keyed by the arrays and their modification times.
std::shared_ptr<const sparsegrid::Layout> CachedLayout(vtkTypeInt64Array* subspaces,
  vtkTypeUInt32Array* hats, bool boundary,
  std::shared_ptr<const sparsegrid::Layout> known = nullptr)
{
  using Key = std::tuple<const void*, vtkMTimeType, const void*, vtkMTimeType, bool>;
  static std::mutex guard;
  static std::map<Key, std::weak_ptr<const sparsegrid::Layout>> cache;
  const Key key{ subspaces, subspaces->GetMTime(), hats, hats->GetMTime(), boundary };
  {
    const std::lock_guard<std::mutex> lock(guard);
    if (known)
      cache[key] = known;
    if (auto found = cache[key].lock())
      return found;
  }
  if (subspaces->GetNumberOfComponents() != 4 || hats->GetNumberOfComponents() != 3)
    throw std::invalid_argument("the image's adaptive grid arrays have the wrong components");
  std::vector<sparsegrid::SubspaceRecord> records(
    static_cast<std::size_t>(subspaces->GetNumberOfTuples()));
  for (std::size_t r = 0; r < records.size(); ++r)
  {
    vtkTypeInt64 row[4];
    subspaces->GetTypedTuple(static_cast<vtkIdType>(r), row);
    for (int d = 0; d < 3; ++d)
      if (row[d] < 0 || row[d] > sparsegrid::MaxLevel)
        throw std::invalid_argument("the image's subspace " + std::to_string(r) +
          " has a level outside [0, " + std::to_string(sparsegrid::MaxLevel) + "]");
    records[r] = { { int(row[0]), int(row[1]), int(row[2]) }, row[3] };
  }
  std::vector<sparsegrid::HatNumbers> numbers(static_cast<std::size_t>(hats->GetNumberOfTuples()));
  if (!numbers.empty())
    std::memcpy(numbers.data(), hats->GetPointer(0), 12 * numbers.size());
  auto layout = std::make_shared<const sparsegrid::Layout>(
    sparsegrid::Layout::FromRecords(records, numbers, boundary));
  const std::lock_guard<std::mutex> lock(guard);
  for (auto it = cache.begin(); it != cache.end();)
    it = it->second.expired() ? cache.erase(it) : std::next(it);
  cache[key] = layout;
  return layout;
}

/// What ParaView's Information panel shows of the grid, in one line.
std::string Summary(const sparsegrid::SparseGrid& grid)
{
  const sparsegrid::Layout& layout = grid.GetLayout();
  if (!layout.IsRegular())
  {
    std::ostringstream text;
    text << "adaptive" << (layout.IsClosed() ? "" : " (not closed)")
         << (grid.HasBoundary() ? " with" : " without") << " boundary: " << grid.GetNumberOfPoints()
         << " points up to level " << layout.GetFinestLevel() << ", "
         << sparsegrid::FormatBytes(
              8.0 * static_cast<double>(grid.GetNumberOfPoints()) + layout.GetIndexBytes())
         << " of coefficients and index";
    return text.str();
  }
  const int level = grid.GetLevel();
  const double axis = std::ldexp(1.0, level) + (grid.HasBoundary() ? 1.0 : -1.0);
  std::ostringstream text;
  text << "level " << level << (grid.HasBoundary() ? " with" : " without")
       << " boundary: " << grid.GetNumberOfPoints() << " points, "
       << sparsegrid::FormatBytes(8.0 * static_cast<double>(grid.GetNumberOfPoints()))
       << " of coefficients; equivalent full grid " << axis << "^3 = " << axis * axis * axis
       << " points";
  return text.str();
}

/// The quantiles of a sample of the interpolant (sgStatistics.h), one tuple of
/// NumberOfQuantiles components, hidden from ParaView's array lists (Color By): ParaView's default
/// opacity map is chosen from them.
vtkSmartPointer<vtkDoubleArray> QuantilesArray(const sparsegrid::SparseGrid& grid)
{
  const std::vector<double> quantiles =
    sparsegrid::Quantiles(sparsegrid::SampleValues(grid), NumberOfQuantiles);
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(QuantilesName);
  array->SetNumberOfComponents(NumberOfQuantiles);
  array->SetNumberOfTuples(1);
  std::copy(quantiles.begin(), quantiles.end(), array->GetPointer(0));
  array->GetInformation()->Set(vtkAbstractArray::GUI_HIDE(), 1);
  return array;
}
} // namespace

//------------------------------------------------------------------------------
std::string vtkSparseGridImage::GetValueArrayName(const std::string& valueName)
{
  if (valueName.empty() || valueName == HeaderName || valueName == CoefficientsName ||
    valueName == SubspacesName || valueName == HatsName || valueName == ValueNameName ||
    valueName == QuantilesName || valueName == SummaryName)
    return "value";
  return valueName;
}

//------------------------------------------------------------------------------
const char* vtkSparseGridImage::GetValueNameArrayName()
{
  return ValueNameName;
}

//------------------------------------------------------------------------------
const char* vtkSparseGridImage::GetQuantilesArrayName()
{
  return QuantilesName;
}

//------------------------------------------------------------------------------
void vtkSparseGridImage::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}

//------------------------------------------------------------------------------
int vtkSparseGridImage::GetFullGridCells(int level)
{
  return 1 << std::min(std::max(level, 0), MaxFullGridLevel);
}

//------------------------------------------------------------------------------
std::shared_ptr<double> vtkSparseGridImage::NewCoefficients(std::int64_t count)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(CoefficientsName);
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(count);
  std::fill_n(array->GetPointer(0), count, 0.0);
  return Share(array);
}

//------------------------------------------------------------------------------
sparsegrid::SparseGrid vtkSparseGridImage::NewGrid(
  int level, const sparsegrid::Bounds& bounds, bool boundary, const std::string& valueName)
{
  sparsegrid::CheckBounds(bounds);
  const std::int64_t count = sparsegrid::Layout::CountPoints(level, boundary);
  sparsegrid::RequireMemory(8.0 * static_cast<double>(count),
    "a level " + std::to_string(level) + (boundary ? " boundary sparse grid (" : " sparse grid (") +
      std::to_string(count) + " coefficients)");
  return sparsegrid::SparseGrid(level, bounds, boundary, valueName, NewCoefficients(count));
}

//------------------------------------------------------------------------------
void vtkSparseGridImage::Interpolate(vtkImageData* image, int level,
  const sparsegrid::Bounds& bounds, bool boundary, const std::string& valueName,
  const sparsegrid::FieldFunction& field, int threads)
{
  sparsegrid::SparseGrid grid = NewGrid(level, bounds, boundary, valueName);
  grid.Interpolate(field, threads);
  Store(grid, image);
}

//------------------------------------------------------------------------------
void vtkSparseGridImage::StoreInformation(
  int level, const sparsegrid::Bounds& bounds, vtkInformation* info)
{
  const int cells = GetFullGridCells(level);
  int extent[6] = { 0, cells, 0, cells, 0, cells };
  double origin[3], spacing[3];
  for (int d = 0; d < 3; ++d)
  {
    origin[d] = bounds[2 * d];
    spacing[d] = (bounds[2 * d + 1] - bounds[2 * d]) / cells;
  }
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  info->Set(vtkDataObject::ORIGIN(), origin, 3);
  info->Set(vtkDataObject::SPACING(), spacing, 3);
}

//------------------------------------------------------------------------------
void vtkSparseGridImage::Store(const sparsegrid::SparseGrid& grid, vtkImageData* image)
{
  const sparsegrid::Layout& layout = grid.GetLayout();
  const int level = layout.GetFinestLevel(); // a regular grid's level
  const int cells = GetFullGridCells(level);
  const sparsegrid::Bounds& bounds = grid.GetBounds();
  image->Initialize();
  image->SetExtent(0, cells, 0, cells, 0, cells);
  image->SetOrigin(bounds[0], bounds[2], bounds[4]);
  image->SetSpacing((bounds[1] - bounds[0]) / cells, (bounds[3] - bounds[2]) / cells,
    (bounds[5] - bounds[4]) / cells);
  image->GetPointData()->Initialize();

  vtkSmartPointer<vtkDoubleArray> coefficients;
  if (const ArrayKeeper* keeper = std::get_deleter<ArrayKeeper>(grid.GetCoefficientBuffer()))
  {
    coefficients = keeper->Array;
    coefficients->SetName(CoefficientsName);
  }
  else
  {
    coefficients = vtkSmartPointer<vtkDoubleArray>::New();
    coefficients->SetName(CoefficientsName);
    coefficients->SetNumberOfTuples(grid.GetNumberOfPoints());
    std::copy_n(grid.GetCoefficients(), grid.GetNumberOfPoints(), coefficients->GetPointer(0));
  }
  vtkNew<vtkDoubleArray> header;
  header->SetName(HeaderName);
  header->SetNumberOfTuples(9);
  header->SetValue(0, layout.IsRegular() ? LayoutVersion : AdaptiveLayoutVersion);
  header->SetValue(1, level);
  header->SetValue(2, grid.HasBoundary() ? 1.0 : 0.0);
  for (int k = 0; k < 6; ++k)
  {
    header->SetValue(3 + k, bounds[k]);
  }
  vtkNew<vtkStringArray> name;
  name->SetName(ValueNameName);
  name->InsertNextValue(grid.GetValueName());

  // What ParaView colours by (Color By, its range for the colour map): the nodal value range.
  vtkNew<vtkDoubleArray> valueRange;
  valueRange->SetName(GetValueArrayName(grid.GetValueName()).c_str());
  valueRange->SetNumberOfTuples(2);
  const auto [lo, hi] = NodalRange(grid);
  valueRange->SetValue(0, lo);
  valueRange->SetValue(1, hi);

  vtkNew<vtkFieldData> fields;
  fields->AddArray(header);
  if (!layout.IsRegular())
  {
    const auto arrays = LayoutArrays(layout);
    CachedLayout(arrays.first, arrays.second, grid.HasBoundary(), grid.GetLayoutPointer());
    fields->AddArray(arrays.first);
    fields->AddArray(arrays.second);
  }
  fields->AddArray(coefficients);
  fields->AddArray(name);
  fields->AddArray(valueRange);
  fields->AddArray(QuantilesArray(grid));
  vtkNew<vtkStringArray> summary;
  summary->SetName(SummaryName);
  summary->InsertNextValue(Summary(grid));
  summary->GetInformation()->Set(vtkAbstractArray::GUI_HIDE(), 1); // Information panel only
  fields->AddArray(summary);
  image->SetFieldData(fields);
}

//------------------------------------------------------------------------------
std::optional<sparsegrid::SparseGrid> vtkSparseGridImage::Extract(
  vtkDataObject* data, std::string& error)
{
  vtkImageData* image = vtkImageData::SafeDownCast(data);
  if (!image)
  {
    error = data ? std::string("a ") + data->GetClassName() + " is not a sparse grid image"
                 : "no data object";
    return std::nullopt;
  }
  vtkFieldData* fields = image->GetFieldData();
  auto* header =
    vtkDoubleArray::SafeDownCast(fields ? fields->GetAbstractArray(HeaderName) : nullptr);
  auto* coefficients =
    vtkDoubleArray::SafeDownCast(fields ? fields->GetAbstractArray(CoefficientsName) : nullptr);
  if (!header || !coefficients)
  {
    error = "the image carries no sparse grid (field data '" + std::string(HeaderName) + "' and '" +
      CoefficientsName + "' as float64 arrays)";
    return std::nullopt;
  }
  const double version = header->GetNumberOfValues() == 9 ? header->GetValue(0) : 0.0;
  if (version != LayoutVersion && version != AdaptiveLayoutVersion)
  {
    error = "the image's sparse grid header has an unknown layout";
    return std::nullopt;
  }
  const double level = header->GetValue(1);
  const double boundary = header->GetValue(2);
  const double lowest = version == LayoutVersion ? sparsegrid::MinLevel : 0;
  if (!(level >= lowest && level <= sparsegrid::MaxLevel) || level != std::floor(level) ||
    (boundary != 0.0 && boundary != 1.0))
  {
    error = "the image's sparse grid header names an invalid level or boundary flag";
    return std::nullopt;
  }
  sparsegrid::Bounds bounds;
  for (int k = 0; k < 6; ++k)
  {
    bounds[k] = header->GetValue(3 + k);
  }
  auto* name = vtkStringArray::SafeDownCast(fields->GetAbstractArray(ValueNameName));
  try
  {
    std::shared_ptr<const sparsegrid::Layout> layout;
    if (version == LayoutVersion)
      layout = std::make_shared<const sparsegrid::Layout>(static_cast<int>(level), boundary == 1.0);
    else
    {
      auto* subspaces = vtkTypeInt64Array::SafeDownCast(fields->GetAbstractArray(SubspacesName));
      auto* hats = vtkTypeUInt32Array::SafeDownCast(fields->GetAbstractArray(HatsName));
      if (!subspaces || !hats)
        throw std::invalid_argument("the image's adaptive grid lacks its field data '" +
          std::string(SubspacesName) + "' (int64) and '" + HatsName + "' (uint32)");
      layout = CachedLayout(subspaces, hats, boundary == 1.0);
      if (layout->GetFinestLevel() != level)
        throw std::invalid_argument("the image's sparse grid header names another finest level");
    }
    const std::int64_t expected = layout->GetNumberOfPoints();
    if (coefficients->GetNumberOfComponents() != 1 || coefficients->GetNumberOfTuples() != expected)
      throw std::invalid_argument("the image holds " +
        std::to_string(coefficients->GetNumberOfValues()) + " sparse grid coefficients but " +
        (layout->IsRegular() ? "a level " + std::to_string(layout->GetLevel()) + " grid"
                             : std::string("its adaptive grid")) +
        " has " + std::to_string(expected));
    return sparsegrid::SparseGrid(layout, bounds,
      name && name->GetNumberOfValues() > 0 ? name->GetValue(0) : std::string("value"),
      Share(coefficients));
  }
  catch (const std::exception& e)
  {
    error = e.what();
    return std::nullopt;
  }
}

namespace
{
/// The grid `data` carries, or nothing (the reason is not needed by the accessors).
std::optional<sparsegrid::SparseGrid> Carried(vtkDataObject* data)
{
  std::string error;
  return vtkSparseGridImage::Extract(data, error);
}
} // namespace

//------------------------------------------------------------------------------
void vtkSparseGridImage::KeepExtentOnFirstPiece(vtkInformation* outInfo, vtkImageData* image)
{
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) &&
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0)
  {
    image->SetExtent(0, -1, 0, -1, 0, -1);
    // ParaView joins the strings of all pieces, skipping empty ones: one summary, not one per
    // rank, and not marked partial as an array missing on some pieces would be.
    if (auto* summary =
          vtkStringArray::SafeDownCast(image->GetFieldData()->GetAbstractArray(SummaryName)))
      summary->SetValue(0, "");
  }
}

//------------------------------------------------------------------------------
bool vtkSparseGridImage::IsSparseGridImage(vtkDataObject* data)
{
  return Carried(data).has_value();
}

//------------------------------------------------------------------------------
int vtkSparseGridImage::GetLevel(vtkDataObject* data)
{
  const auto grid = Carried(data);
  return grid ? grid->GetLayout().GetFinestLevel() : -1;
}

//------------------------------------------------------------------------------
bool vtkSparseGridImage::IsAdaptive(vtkDataObject* data)
{
  const auto grid = Carried(data);
  return grid && !grid->IsRegular();
}

//------------------------------------------------------------------------------
vtkTypeInt64Array* vtkSparseGridImage::GetSubspaces(vtkDataObject* data)
{
  return IsAdaptive(data)
    ? vtkTypeInt64Array::SafeDownCast(data->GetFieldData()->GetAbstractArray(SubspacesName))
    : nullptr;
}

//------------------------------------------------------------------------------
vtkTypeUInt32Array* vtkSparseGridImage::GetHats(vtkDataObject* data)
{
  return IsAdaptive(data)
    ? vtkTypeUInt32Array::SafeDownCast(data->GetFieldData()->GetAbstractArray(HatsName))
    : nullptr;
}

//------------------------------------------------------------------------------
vtkIdType vtkSparseGridImage::GetNumberOfCoefficients(vtkDataObject* data)
{
  const auto grid = Carried(data);
  return grid ? grid->GetNumberOfPoints() : -1;
}

//------------------------------------------------------------------------------
vtkDoubleArray* vtkSparseGridImage::GetCoefficients(vtkDataObject* data)
{
  const auto grid = Carried(data);
  return grid ? std::get_deleter<ArrayKeeper>(grid->GetCoefficientBuffer())->Array.Get() : nullptr;
}

//------------------------------------------------------------------------------
int vtkSparseGridImage::GetBoundary(vtkDataObject* data)
{
  const auto grid = Carried(data);
  return grid ? (grid->HasBoundary() ? 1 : 0) : -1;
}

//------------------------------------------------------------------------------
bool vtkSparseGridImage::GetBounds(vtkDataObject* data, double bounds[6])
{
  const auto grid = Carried(data);
  if (grid)
  {
    std::copy(grid->GetBounds().begin(), grid->GetBounds().end(), bounds);
  }
  return grid.has_value();
}

//------------------------------------------------------------------------------
std::string vtkSparseGridImage::GetValueName(vtkDataObject* data)
{
  const auto grid = Carried(data);
  return grid ? grid->GetValueName() : std::string();
}

//------------------------------------------------------------------------------
bool vtkSparseGridImage::GetValueRange(vtkDataObject* data, double range[2])
{
  const auto grid = Carried(data);
  if (!grid)
    return false;
  std::tie(range[0], range[1]) = NodalRange(*grid);
  return true;
}

//------------------------------------------------------------------------------
bool vtkSparseGridImage::Create(vtkImageData* image, int level, bool boundary,
  const double bounds[6], const char* valueName, vtkDoubleArray* coefficients)
{
  try
  {
    if (!image || !coefficients || !bounds)
    {
      throw std::invalid_argument("an image, bounds and a coefficient array are required");
    }
    const std::int64_t expected = sparsegrid::Layout::CountPoints(level, boundary);
    if (coefficients->GetNumberOfComponents() != 1 || coefficients->GetNumberOfTuples() != expected)
    {
      throw std::invalid_argument("a level " + std::to_string(level) + " grid needs " +
        std::to_string(expected) + " single-component coefficients, the array has " +
        std::to_string(coefficients->GetNumberOfValues()));
    }
    sparsegrid::Bounds box;
    std::copy(bounds, bounds + 6, box.begin());
    Store(sparsegrid::SparseGrid(
            level, box, boundary, valueName ? valueName : "value", Share(coefficients)),
      image);
  }
  catch (const std::exception& error)
  {
    vtkGenericWarningMacro("vtkSparseGridImage::Create: " << error.what());
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkSparseGridImage::CreateAdaptive(vtkImageData* image, vtkTypeInt64Array* subspaces,
  vtkTypeUInt32Array* hats, bool boundary, const double bounds[6], const char* valueName,
  vtkDoubleArray* coefficients)
{
  try
  {
    if (!image || !subspaces || !hats || !coefficients || !bounds)
    {
      throw std::invalid_argument(
        "an image, subspace and hat arrays, bounds and a coefficient array are required");
    }
    const auto layout = CachedLayout(subspaces, hats, boundary);
    if (coefficients->GetNumberOfComponents() != 1 ||
      coefficients->GetNumberOfTuples() != layout->GetNumberOfPoints())
    {
      throw std::invalid_argument("the grid needs " + std::to_string(layout->GetNumberOfPoints()) +
        " single-component coefficients, the array has " +
        std::to_string(coefficients->GetNumberOfValues()));
    }
    sparsegrid::Bounds box;
    std::copy(bounds, bounds + 6, box.begin());
    Store(sparsegrid::SparseGrid(layout, box, valueName ? valueName : "value", Share(coefficients)),
      image);
  }
  catch (const std::exception& error)
  {
    vtkGenericWarningMacro("vtkSparseGridImage::CreateAdaptive: " << error.what());
    return false;
  }
  return true;
}
