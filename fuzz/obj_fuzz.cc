// Target `obj`: an OBJ sequence (codec/io/obj_sequence.h) as a folder of frame
// files. The input holds the frames' texts separated by lines "#famc-frame"
// (at most 8 frames); they are written to a scratch folder as frame_1.obj,
// frame_2.obj, ... and read with ReadObjSequence, as `famcbench` reads a
// folder: listing, natural order, parsing and the checks across frames.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "codec/io/obj_sequence.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = famc::fuzz::Text(data, size);
  famc::fuzz::ClearScratchDir();
  constexpr std::string_view kSeparator = "#famc-frame\n";
  size_t begin = 0;
  for (int frame = 1; frame <= 8; ++frame) {
    const size_t end = text.find(kSeparator, begin);
    const std::string_view part = std::string_view(text).substr(begin, end == std::string::npos ? end : end - begin);
    famc::fuzz::WriteScratchFile("frame_" + std::to_string(frame) + ".obj", part);
    if (end == std::string::npos) break;
    begin = end + kSeparator.size();
  }
  (void)famc::ReadObjSequence(famc::fuzz::ScratchDir());
  famc::ObjMesh mesh;
  (void)famc::ParseObj(text, "fuzz.obj", &mesh);
  return 0;
}
