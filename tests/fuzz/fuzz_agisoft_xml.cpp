#include "tests/fuzz/harnesses.h"
#include "tests/fuzz/scratch.h"

#include <string>

#include "io/agisoft/agisoft_project.h"

namespace ulr::fuzz {

int AgisoftXml(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  Answer([&] { ParseAgisoftDocument(xml, "doc.xml"); });
  Answer([&] { ParseAgisoftChunk(xml, "chunk.zip:doc.xml"); });
  Answer([&] { ParseAgisoftFrame(xml, "frame.zip:doc.xml"); });
  Answer([&] { ParseAgisoftPointCloudIndex(xml, "point_cloud.zip:doc.xml"); });
  Answer([&] { ParseAgisoftMaskIndex(xml, "masks.zip:doc.xml"); });
  Answer([&] { ParseAgisoftModelIndex(xml, "model.zip:doc.xml"); });
  Answer([&] { ParsePsxStub(xml, "project.psx", "project"); });
  return 0;
}

}  // namespace ulr::fuzz

#ifdef ULR_LIBFUZZER
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return ulr::fuzz::AgisoftXml(data, size); }
#endif
