// Tests that the readers and writers refuse bad input: a missing file, a file of another kind, a
// truncated or corrupted .sgrid file, an SG++ grid without its surpluses and an input that carries
// no sparse grid each fail the request with an error naming the problem, and a reader that
// failed reads a good file afterwards.

#include "vtkCommand.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkSGppReader.h"
#include "vtkSGppWriter.h"
#include "vtkSparseGridImage.h"
#include "vtkSparseGridReader.h"
#include "vtkSparseGridSource.h"
#include "vtkSparseGridWriter.h"
#include "vtkTasmanianReader.h"
#include "vtkTestErrorObserver.h"
#include "vtkTestUtilities.h"

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

namespace
{
// Updates `reader`; true when the update failed, the reader reported an error containing
// `expected` and the output carries no grid. The observers also keep the expected errors off the
// output, where the test's fail pattern would catch them.
bool FailsWith(vtkSparseGridReader* reader, const std::string& expected)
{
  vtkNew<vtkTest::ErrorObserver> readerErrors;
  vtkNew<vtkTest::ErrorObserver> pipelineErrors;
  reader->AddObserver(vtkCommand::ErrorEvent, readerErrors);
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, pipelineErrors);
  const int updated = reader->GetExecutive()->Update();
  reader->RemoveAllObservers();
  reader->GetExecutive()->RemoveAllObservers();
  const std::string message = readerErrors->GetErrorMessage();
  if (updated || message.find(expected) == std::string::npos ||
    vtkSparseGridImage::IsSparseGridImage(reader->GetOutput()))
  {
    std::cerr << reader->GetClassName() << " on " << reader->GetFileName()
              << (updated ? " succeeded" : " failed") << " with the error \"" << message
              << "\"; expected a failure naming \"" << expected << "\"\n";
    return false;
  }
  return true;
}

std::string ReadFile(const std::string& fileName)
{
  std::ifstream in(fileName, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteFile(const std::string& fileName, const std::string& bytes)
{
  std::ofstream(fileName, std::ios::binary) << bytes;
}
} // namespace

int TestSparseGridBadInput(int argc, char* argv[])
{
  char* temporary =
    vtkTestUtilities::GetArgOrEnvOrDefault("-T", argc, argv, "VTK_TEMP_DIR", "Testing/Temporary");
  const std::string prefix = std::string(temporary) + "/TestSparseGridBadInput";
  delete[] temporary;

  vtkNew<vtkSparseGridSource> source;
  source->SetLevel(4);
  vtkNew<vtkSparseGridWriter> writer;
  writer->SetInputConnection(source->GetOutputPort());
  writer->SetFileName((prefix + ".sgrid").c_str());
  writer->Write();
  const std::string good = ReadFile(prefix + ".sgrid");
  WriteFile(prefix + "_text.sgrid", std::string(good.size(), '#'));
  WriteFile(prefix + "_truncated.sgrid", good.substr(0, good.size() / 2));
  std::string corrupt = good;
  corrupt[corrupt.size() / 2] ^= 0x10;
  WriteFile(prefix + "_corrupt.sgrid", corrupt);

  bool ok = true;
  vtkNew<vtkSparseGridReader> reader;
  reader->SetFileName((prefix + "_missing.sgrid").c_str());
  ok = FailsWith(reader, "cannot open") && ok;
  reader->SetFileName((prefix + "_text.sgrid").c_str());
  ok = FailsWith(reader, "wrong magic") && ok;
  reader->SetFileName((prefix + "_truncated.sgrid").c_str());
  ok = FailsWith(reader, "truncated") && ok;
  reader->SetFileName((prefix + "_corrupt.sgrid").c_str());
  ok = FailsWith(reader, "checksum mismatch") && ok;

  reader->SetFileName((prefix + ".sgrid").c_str());
  reader->Update();
  if (vtkSparseGridImage::GetLevel(reader->GetOutput()) != 4)
  {
    std::cerr << "After its failures the reader does not read a good file\n";
    ok = false;
  }

  vtkNew<vtkTasmanianReader> tasmanianReader;
  tasmanianReader->SetFileName((prefix + ".sgrid").c_str());
  ok = FailsWith(tasmanianReader, "Cannot read sparse grid") && ok;

  // A grid without the surplus file beside it.
  vtkNew<vtkSGppWriter> sgppWriter;
  sgppWriter->SetInputConnection(source->GetOutputPort());
  sgppWriter->SetFileName((prefix + ".grid").c_str());
  sgppWriter->SetSurplusFileName((prefix + "_elsewhere.alpha").c_str());
  sgppWriter->Write();
  vtkNew<vtkSGppReader> sgppReader;
  sgppReader->SetFileName((prefix + ".grid").c_str());
  ok = FailsWith(sgppReader, prefix + ".alpha") && ok;

  // A plain image carries no sparse grid: nothing to write.
  vtkNew<vtkImageData> plain;
  plain->SetDimensions(4, 4, 4);
  vtkNew<vtkSparseGridWriter> plainWriter;
  plainWriter->SetInputData(plain);
  plainWriter->SetFileName((prefix + "_plain.sgrid").c_str());
  vtkNew<vtkTest::ErrorObserver> writerErrors;
  plainWriter->AddObserver(vtkCommand::ErrorEvent, writerErrors);
  if (plainWriter->Write() && plainWriter->GetErrorCode() == 0)
  {
    std::cerr << "Writing an image without a sparse grid succeeded\n";
    ok = false;
  }
  if (writerErrors->CheckErrorMessage("Cannot write") != 0)
  {
    ok = false;
  }
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
