// Tests the writers and readers of .sgrid, SG++ and Tasmanian files: a grid written and read
// back must come back bit for bit (all three formats store the surpluses exactly), with its level,
// boundary and bounds, with and without boundary hats.

#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkSGppReader.h"
#include "vtkSGppWriter.h"
#include "vtkSparseGridImage.h"
#include "vtkSparseGridReader.h"
#include "vtkSparseGridSource.h"
#include "vtkSparseGridWriter.h"
#include "vtkTasmanianReader.h"
#include "vtkTasmanianWriter.h"
#include "vtkTestUtilities.h"

#include <cstdlib>
#include <iostream>
#include <string>

namespace
{
bool SameGrid(vtkImageData* written, vtkImageData* read, const std::string& fileName)
{
  double writtenBounds[6], readBounds[6];
  if (!vtkSparseGridImage::IsSparseGridImage(read) ||
    vtkSparseGridImage::GetLevel(read) != vtkSparseGridImage::GetLevel(written) ||
    vtkSparseGridImage::GetBoundary(read) != vtkSparseGridImage::GetBoundary(written) ||
    !vtkSparseGridImage::GetBounds(written, writtenBounds) ||
    !vtkSparseGridImage::GetBounds(read, readBounds))
  {
    std::cerr << fileName << ": read back with another level or boundary, or no grid at all\n";
    return false;
  }
  for (int k = 0; k < 6; ++k)
  {
    if (readBounds[k] != writtenBounds[k])
    {
      std::cerr << fileName << ": bound " << k << " is " << readBounds[k] << ", written "
                << writtenBounds[k] << "\n";
      return false;
    }
  }
  vtkDoubleArray* expected = vtkSparseGridImage::GetCoefficients(written);
  vtkDoubleArray* actual = vtkSparseGridImage::GetCoefficients(read);
  if (actual->GetNumberOfValues() != expected->GetNumberOfValues())
  {
    std::cerr << fileName << ": " << actual->GetNumberOfValues() << " coefficients read, "
              << expected->GetNumberOfValues() << " written\n";
    return false;
  }
  for (vtkIdType k = 0; k < expected->GetNumberOfValues(); ++k)
  {
    if (actual->GetValue(k) != expected->GetValue(k))
    {
      std::cerr.precision(17);
      std::cerr << fileName << ": coefficient " << k << " is " << actual->GetValue(k)
                << ", written " << expected->GetValue(k) << "\n";
      return false;
    }
  }
  return true;
}

bool RoundTrip(vtkSparseGridSource* source, vtkSparseGridWriter* writer,
  vtkSparseGridReader* reader, const std::string& fileName)
{
  writer->SetInputConnection(source->GetOutputPort());
  writer->SetFileName(fileName.c_str());
  if (!writer->Write() || writer->GetErrorCode() != 0)
  {
    std::cerr << "Cannot write " << fileName << "\n";
    return false;
  }
  reader->SetFileName(fileName.c_str());
  reader->Update();
  return SameGrid(source->GetOutput(), reader->GetOutput(), fileName);
}
} // namespace

int TestSparseGridReaderWriter(int argc, char* argv[])
{
  char* temporary =
    vtkTestUtilities::GetArgOrEnvOrDefault("-T", argc, argv, "VTK_TEMP_DIR", "Testing/Temporary");
  const std::string prefix = std::string(temporary) + "/TestSparseGridReaderWriter";
  delete[] temporary;

  vtkNew<vtkSparseGridSource> source;
  source->SetSceneName("galaxy");
  source->SetLevel(5);
  bool ok = true;
  for (bool boundary : { true, false })
  {
    source->SetBoundary(boundary);
    source->Update();
    const std::string name = prefix + (boundary ? "_boundary" : "_zero");

    vtkNew<vtkSparseGridWriter> writer;
    vtkNew<vtkSparseGridReader> reader;
    ok = RoundTrip(source, writer, reader, name + ".sgrid") && ok;
    if (vtkSparseGridReader::CanReadFile((name + ".sgrid").c_str()) != 1 ||
      vtkSGppReader::CanReadFile((name + ".sgrid").c_str()) != 0 ||
      vtkTasmanianReader::CanReadFile((name + ".sgrid").c_str()) != 0)
    {
      std::cerr << "Only vtkSparseGridReader should claim " << name << ".sgrid\n";
      ok = false;
    }

    // SG++ keeps the surpluses beside the grid, in a file with the extension .alpha.
    vtkNew<vtkSGppWriter> sgppWriter;
    vtkNew<vtkSGppReader> sgppReader;
    ok = RoundTrip(source, sgppWriter, sgppReader, name + ".grid") && ok;
    if (sgppReader->GetSurplusFileToRead() != name + ".alpha")
    {
      std::cerr << "The SG++ reader looks for the surpluses in "
                << sgppReader->GetSurplusFileToRead() << "\n";
      ok = false;
    }

    for (bool binary : { false, true })
    {
      vtkNew<vtkTasmanianWriter> tasmanianWriter;
      tasmanianWriter->SetBinary(binary);
      vtkNew<vtkTasmanianReader> tasmanianReader;
      ok = RoundTrip(source, tasmanianWriter, tasmanianReader,
             name + (binary ? "_binary.tsg" : "_ascii.tsg")) &&
        ok;
    }
  }
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
