/**
 * @file FuzzMeshFileCheck.cxx
 * @brief libFuzzer entry point for bubbleflow::CheckMeshBuffer (issue 21).
 *
 * Any input must give Ok or a refusal with a message, never a crash, a hang,
 * an escaping exception or an allocation sized by a count in the file. The
 * last byte picks the name the bytes are checked under (.stl, .obj, .ply or
 * none: the extension chooses the wording for unrecognised content) and a
 * small or the default triangle cap, so both the cap and the walk over
 * large counts are exercised.
 */
#include "MeshFileCheck.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const char* const names[] = { "fuzz.stl", "fuzz.obj", "fuzz.ply", "fuzz" };
  const std::uint8_t last = size > 0 ? data[size - 1] : 0;
  bubbleflow::MeshFileCheckOptions options;
  if (last & 4)
  {
    options.MaxTriangles = 64;
    options.MaxVertices = 64;
  }
  const bubbleflow::MeshFileReport report =
    bubbleflow::CheckMeshBuffer(data, size, options, names[last & 3]);
  if (report.Ok())
  {
    if (!report.Message.empty() || report.Triangles == 0 || report.Faces == 0 ||
      report.Vertices == 0 || report.Triangles > options.MaxTriangles ||
      report.Format == bubbleflow::MeshFileFormat::Unknown)
    {
      std::abort(); // inconsistent success
    }
  }
  else if (report.Message.empty())
  {
    std::abort(); // every refusal must explain itself
  }
  return 0;
}
