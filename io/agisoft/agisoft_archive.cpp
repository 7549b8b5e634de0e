#include "io/agisoft/agisoft_archive.h"

#include <algorithm>
#include <cctype>
#include <map>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/zip_archive.h"

namespace ulr {
namespace fs = std::filesystem;
namespace {

// A project's doc.xml lists chunks, cameras and sensors: a few MB for thousands of
// photos. More is not a project but a bomb, refused before it is inflated.
constexpr uint64_t kMaxDocumentBytes = uint64_t{256} << 20;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A member path inside an archive, relative to another member's folder, kept inside.
std::string MemberBeside(const std::string& member, const std::string& relative, const std::string& archive) {
  const std::string joined = (fs::path(member).parent_path() / relative).lexically_normal().generic_string();
  if (!IsSafeMemberName(joined)) {
    throw Error(StrCat(archive, ": path '", relative, "' leaves the archive (from ", member, ")"));
  }
  return joined;
}

const AgisoftChunk& ChooseChunk(const std::vector<AgisoftChunk>& chunks, int wanted, int active, const std::string& source) {
  const int id = wanted >= 0 ? wanted : active;
  for (const AgisoftChunk& c : chunks) {
    if (c.id == id) return c;
  }
  if (wanted >= 0) throw Error(StrCat(source, ": no chunk with id ", wanted));
  return chunks.front();
}

int ChooseChunkId(const std::map<int, std::string>& paths, int wanted, int active, const std::string& source) {
  const int id = wanted >= 0 ? wanted : active;
  if (paths.count(id)) return id;
  if (wanted >= 0) throw Error(StrCat(source, ": no chunk with id ", wanted));
  return paths.begin()->first;
}

// Tie points and their projections of a flat project, read from its zip.
void ReadTiePoints(const ZipArchive& zip, AgisoftProject& p) {
  if (p.chunk.tie_points_path.empty() || !zip.Has(p.chunk.tie_points_path)) return;
  p.tie_points = ParseAgisoftPoints(zip.Read(p.chunk.tie_points_path), zip.name() + ":" + p.chunk.tie_points_path);
  for (const auto& [camera, path] : p.chunk.projections_paths) {
    if (zip.Has(path)) p.projections[camera] = ParseAgisoftProjections(zip.Read(path), zip.name() + ":" + path);
  }
}

// A nested tree (project.zip's doc.xml -> chunk.zip -> frame.zip), each read by `open`
// from a path relative to the tree's root.
template <typename OpenZip>
void LoadNested(const AgisoftDocument& doc, int chunk_id, const std::string& source, const fs::path& root_folder,
                OpenZip open, AgisoftProject& p) {
  const int id = ChooseChunkId(doc.chunk_paths, chunk_id, doc.active_chunk_id, source);
  const std::string chunk_path = doc.chunk_paths.at(id);
  const ZipArchive chunk_zip = open(chunk_path);
  p.chunk = ParseAgisoftChunk(chunk_zip.Read("doc.xml", kMaxDocumentBytes), chunk_zip.name() + ":doc.xml");
  p.chunk.id = id;
  p.photo_bases.assign(p.chunk.cameras.size(), root_folder);
  for (const auto& [frame_id, frame_path] : p.chunk.frame_paths) {
    const std::string frame_member = MemberBeside(chunk_path, frame_path, source);
    const ZipArchive frame_zip = open(frame_member);
    const std::map<int, std::string> photos =
        ParseAgisoftFramePhotos(frame_zip.Read("doc.xml", kMaxDocumentBytes), frame_zip.name() + ":doc.xml");
    for (size_t i = 0; i < p.chunk.cameras.size(); ++i) {
      const auto photo = photos.find(p.chunk.cameras[i].id);
      if (photo == photos.end()) continue;
      p.chunk.cameras[i].photo_path = photo->second;
      p.photo_bases[i] = root_folder / fs::path(frame_member).parent_path();  // paths are relative to frame.zip
    }
  }
}

}  // namespace

AgisoftProject LoadAgisoftProject(const fs::path& project, int chunk_id) {
  if (!fs::is_regular_file(project)) ThrowIn(project, "no such project file");
  const std::string ext = Lower(project.extension().string());
  const fs::path folder = project.parent_path();
  AgisoftProject p;
  if (ext == ".psz") {
    const ZipArchive zip = ZipArchive::Open(project);
    if (!zip.Has("doc.xml")) ThrowIn(project, "holds no doc.xml: not a PhotoScan/Metashape project");
    const AgisoftDocument doc = ParseAgisoftDocument(zip.Read("doc.xml", kMaxDocumentBytes), project.string() + ":doc.xml");
    if (!doc.chunks.empty()) {
      p.layout = "psz (flat doc.xml)";
      p.chunk = ChooseChunk(doc.chunks, chunk_id, doc.active_chunk_id, project.string());
      p.photo_bases.assign(p.chunk.cameras.size(), folder);  // stored paths are relative to the .psz
      ReadTiePoints(zip, p);
    } else {
      p.layout = "psz (nested archives)";
      LoadNested(doc, chunk_id, project.string(), folder,
                 [&](const std::string& member) {
                   return ZipArchive::FromBytes(zip.Read(member), project.string() + ":" + member, &zip);
                 },
                 p);
    }
  } else if (ext == ".psx") {
    const std::string stub = ReadWholeFile(project);
    const fs::path project_zip = folder / ParsePsxStub(stub, project.string(), project.stem().string());
    const fs::path files = project_zip.parent_path();
    const ZipArchive zip = ZipArchive::Open(project_zip);
    const AgisoftDocument doc = ParseAgisoftDocument(zip.Read("doc.xml", kMaxDocumentBytes), project_zip.string() + ":doc.xml");
    if (doc.chunk_paths.empty()) ThrowIn(project_zip, "lists no chunk archives");
    p.layout = "psx (nested archives)";
    LoadNested(doc, chunk_id, project_zip.string(), files,
               [&](const std::string& member) {
                 if (!IsSafeMemberName(member)) ThrowIn(project_zip, StrCat("path '", member, "' leaves the project"));
                 return ZipArchive::Open(files / member, &zip);
               },
               p);
  } else if (ext == ".xml") {
    const std::string xml = ReadWholeFile(project);
    const AgisoftDocument doc = ParseAgisoftDocument(xml, project.string());
    if (doc.chunks.empty()) ThrowIn(project, "has no <chunk>");
    p.layout = "cameras.xml";
    p.chunk = ChooseChunk(doc.chunks, chunk_id, doc.active_chunk_id, project.string());
    p.photo_bases.assign(p.chunk.cameras.size(), folder);
  } else {
    ThrowIn(project, "not an Agisoft project (expected .psz, .psx or cameras .xml)");
  }
  return p;
}

std::string AgisoftStoredFileName(const std::string& stored) {
  const size_t slash = stored.find_last_of("/\\");
  return slash == std::string::npos ? stored : stored.substr(slash + 1);
}

}  // namespace ulr
