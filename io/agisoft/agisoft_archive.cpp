#include "io/agisoft/agisoft_archive.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <map>
#include <optional>

#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/core/zip_archive.h"
#include "io/ply/ply.h"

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

// Where a project's members are: inside one .psz (flat or holding a tree), or files of a
// .psx's NAME.files/ tree. Member paths are relative to the tree's root.
struct ProjectTree {
  std::function<bool(const std::string&)> has;
  std::function<ZipArchive(const std::string&)> open;     // a member that is a zip archive
  std::function<std::string(const std::string&)> read;    // a member's bytes
  std::function<std::string(const std::string&)> name;   // a member, for errors and summaries
};

bool EndsWithPly(const std::string& path) { return Lower(fs::path(path).extension().string()) == ".ply"; }

// A frame's tie point tables from `zip` (members at its root), checked against each other
// and the chunk: every id within the tracks table, every projection's camera in the chunk.
void ReadTieTables(const ZipArchive& zip, const AgisoftTiePointTables& tables, AgisoftProject& p) {
  const auto source = [&](const std::string& member) { return zip.name() + ":" + member; };
  if (!zip.Has(tables.points)) {
    p.notes.push_back(StrCat(zip.name(), " lists tie points in ", tables.points, ", which it does not hold"));
    return;
  }
  std::optional<size_t> tracks;
  if (!tables.tracks.empty() && zip.Has(tables.tracks)) {
    tracks = CountAgisoftTracks(zip.Read(tables.tracks), source(tables.tracks));
  }
  const auto check_id = [&](int64_t id, const std::string& member, const char* kind, size_t row) {
    if (tracks && static_cast<uint64_t>(id) >= *tracks) {
      throw Error(StrCat(source(member), ": ", kind, " ", row, " has track id ", id, ", past the ", *tracks,
                         " tracks of ", tables.tracks));
    }
  };
  std::vector<AgisoftTiePoint> points = ParseAgisoftPoints(zip.Read(tables.points), source(tables.points));
  for (size_t r = 0; r < points.size(); ++r) check_id(points[r].id, tables.points, "point", r);
  std::map<int, std::vector<AgisoftProjection>> projections;
  for (const auto& [camera, member] : tables.projections) {
    if (!p.chunk.FindCamera(camera)) {
      throw Error(StrCat(source(member), ": projections of camera ", camera, ", which chunk ", p.chunk.id,
                         " does not have"));
    }
    if (!zip.Has(member)) {
      p.notes.push_back(StrCat(zip.name(), " lists camera ", camera, "'s projections in ", member,
                               ", which it does not hold"));
      continue;
    }
    std::vector<AgisoftProjection> observed = ParseAgisoftProjections(zip.Read(member), source(member));
    for (size_t r = 0; r < observed.size(); ++r) check_id(observed[r].id, member, "projection", r);
    projections[camera] = std::move(observed);
  }
  p.tie_points = std::move(points);
  p.projections = std::move(projections);
  p.tie_points_source = source(tables.points);
}

// A point_cloud.zip's tables: as its doc.xml lists them, else by the names Agisoft gives
// them (points*.ply, tracks*.ply, pK.ply or projectionsK.ply for camera K).
AgisoftTiePointTables TablesInArchive(const ZipArchive& zip) {
  if (zip.Has("doc.xml")) return ParseAgisoftPointCloudIndex(zip.Read("doc.xml", kMaxDocumentBytes), zip.name() + ":doc.xml");
  AgisoftTiePointTables tables;
  for (const std::string& member : zip.Names()) {
    const std::string stem = Lower(fs::path(member).stem().string());
    if (!EndsWithPly(member) || member.find('/') != std::string::npos) continue;
    const auto camera_after = [&](const std::string& prefix) -> int {
      if (stem.size() <= prefix.size() || stem.rfind(prefix, 0) != 0) return -1;
      const std::string digits = stem.substr(prefix.size());
      if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return -1;
      return std::stoi(digits);
    };
    if (stem.rfind("points", 0) == 0) tables.points = member;
    else if (stem.rfind("tracks", 0) == 0) tables.tracks = member;
    else if (const int camera = camera_after("projections"); camera >= 0) tables.projections[camera] = member;
    else if (const int other = camera_after("p"); other >= 0) tables.projections[other] = member;
  }
  if (tables.points.empty()) ThrowIn(zip.name(), "holds no doc.xml and no points PLY: not a tie point archive");
  return tables;
}

// The frame's model: the chunk's active one, else the first (with a note). A .ply member
// is the mesh itself; a model.zip names its mesh in doc.xml (else holds one PLY).
void ReadModel(const ProjectTree& tree, const std::string& base, const AgisoftFrameProducts& products,
               const std::string& source, AgisoftProject& p) {
  if (products.models.empty()) return;
  auto chosen = products.models.find(p.chunk.active_model_id);
  if (chosen == products.models.end()) {
    chosen = products.models.begin();
    if (products.models.size() > 1) {
      p.notes.push_back(StrCat("the frame holds ", products.models.size(), " models and none is marked active: model ",
                               chosen->first, " taken"));
    }
  } else if (products.models.size() > 1) {
    p.notes.push_back(StrCat("model ", chosen->first, " of ", products.models.size(), " taken (the active one)"));
  }
  const std::string member = MemberBeside(base, chosen->second, source);
  if (!tree.has(member)) {
    p.notes.push_back(StrCat("the frame names the model ", tree.name(member), ", which is missing"));
    return;
  }
  if (EndsWithPly(member)) {
    p.model_source = tree.name(member);
    p.model = ReadPlyBytes(tree.read(member), p.model_source);
  } else {
    const ZipArchive zip = tree.open(member);
    std::string mesh;
    if (zip.Has("doc.xml")) {
      mesh = MemberBeside("doc.xml", ParseAgisoftModelIndex(zip.Read("doc.xml", kMaxDocumentBytes), zip.name() + ":doc.xml"),
                          zip.name());
    } else {
      for (const std::string& name : zip.Names()) {
        if (EndsWithPly(name)) {
          if (!mesh.empty()) ThrowIn(zip.name(), StrCat("holds no doc.xml and more than one PLY (", mesh, ", ", name, ")"));
          mesh = name;
        }
      }
      if (mesh.empty()) ThrowIn(zip.name(), "holds no PLY mesh (and no doc.xml naming one)");
    }
    p.model_source = zip.name() + ":" + mesh;
    p.model = ReadPlyBytes(zip.Read(mesh), p.model_source);
  }
  if (p.model->faces.empty()) ThrowIn(p.model_source, "has no faces: not a mesh");
}

// The frame's masks.zip: one image per camera id, as its doc.xml lists them.
void ReadMasks(const ProjectTree& tree, const std::string& base, const AgisoftFrameProducts& products,
               const std::string& source, AgisoftProject& p) {
  if (products.masks.empty()) return;
  const std::string member = MemberBeside(base, products.masks, source);
  if (!tree.has(member)) {
    p.notes.push_back(StrCat("the frame names the masks ", tree.name(member), ", which are missing"));
    return;
  }
  const ZipArchive zip = tree.open(member);
  if (!zip.Has("doc.xml")) ThrowIn(zip.name(), "holds no doc.xml: not a mask archive");
  for (const auto& [camera, mask] : ParseAgisoftMaskIndex(zip.Read("doc.xml", kMaxDocumentBytes), zip.name() + ":doc.xml")) {
    if (!p.chunk.FindCamera(camera)) throw Error(StrCat(zip.name(), ":", mask, ": mask of camera ", camera, ", which chunk ", p.chunk.id, " does not have"));
    const std::string member_name = MemberBeside("doc.xml", mask, zip.name());
    p.masks[camera] = {member_name, zip.Read(member_name)};
  }
  p.masks_source = zip.name();
}

// Everything a frame refers to, `base` being the member its paths are relative to.
void ReadFrameProducts(const ProjectTree& tree, const std::string& base, const AgisoftFrame& frame,
                       const std::string& source, AgisoftProject& p) {
  ReadModel(tree, base, frame.products, source, p);
  ReadMasks(tree, base, frame.products, source, p);
  if (!frame.products.point_cloud.empty()) {
    const std::string member = MemberBeside(base, frame.products.point_cloud, source);
    if (!tree.has(member)) {
      p.notes.push_back(StrCat("the frame names the tie points ", tree.name(member), ", which are missing"));
    } else {
      const ZipArchive zip = tree.open(member);
      ReadTieTables(zip, TablesInArchive(zip), p);
    }
  }
}

// A nested tree (project.zip's doc.xml -> chunk.zip -> frame.zip), each read from a path
// relative to the tree's root.
void LoadNested(const AgisoftDocument& doc, int chunk_id, const std::string& source, const fs::path& root_folder,
                const ProjectTree& tree, AgisoftProject& p) {
  const int id = ChooseChunkId(doc.chunk_paths, chunk_id, doc.active_chunk_id, source);
  const std::string chunk_path = doc.chunk_paths.at(id);
  const ZipArchive chunk_zip = tree.open(chunk_path);
  p.chunk = ParseAgisoftChunk(chunk_zip.Read("doc.xml", kMaxDocumentBytes), chunk_zip.name() + ":doc.xml");
  p.chunk.id = id;
  p.photo_bases.assign(p.chunk.cameras.size(), root_folder);
  bool first_frame = true;
  for (const auto& [frame_id, frame_path] : p.chunk.frame_paths) {
    const std::string frame_member = MemberBeside(chunk_path, frame_path, source);
    AgisoftFrame frame;
    {
      const ZipArchive frame_zip = tree.open(frame_member);
      frame = ParseAgisoftFrame(frame_zip.Read("doc.xml", kMaxDocumentBytes), frame_zip.name() + ":doc.xml");
    }
    for (size_t i = 0; i < p.chunk.cameras.size(); ++i) {
      const auto photo = frame.photos.find(p.chunk.cameras[i].id);
      if (photo == frame.photos.end()) continue;
      p.chunk.cameras[i].photo_path = photo->second;
      p.photo_bases[i] = root_folder / fs::path(frame_member).parent_path();  // paths are relative to frame.zip
    }
    // More than one frame is a 4D capture: the products of the first are the proxy's.
    if (first_frame) ReadFrameProducts(tree, frame_member, frame, source, p);
    first_frame = false;
  }
}

ProjectTree TreeInZip(const ZipArchive& zip, const fs::path& project) {
  return {[&zip](const std::string& m) { return zip.Has(m); },
          [&zip, project](const std::string& m) {
            return ZipArchive::FromBytes(zip.Read(m), project.string() + ":" + m, &zip);
          },
          [&zip](const std::string& m) { return zip.Read(m); },
          [project](const std::string& m) { return project.string() + ":" + m; }};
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
    const ProjectTree tree = TreeInZip(zip, project);
    if (!doc.chunks.empty()) {
      p.layout = "psz (flat doc.xml)";
      p.chunk = ChooseChunk(doc.chunks, chunk_id, doc.active_chunk_id, project.string());
      p.photo_bases.assign(p.chunk.cameras.size(), folder);  // stored paths are relative to the .psz
      if (!p.chunk.frame.tie_points.points.empty()) ReadTieTables(zip, p.chunk.frame.tie_points, p);
      ReadFrameProducts(tree, "doc.xml", p.chunk.frame, project.string(), p);
    } else {
      p.layout = "psz (nested archives)";
      LoadNested(doc, chunk_id, project.string(), folder, tree, p);
    }
  } else if (ext == ".psx") {
    const std::string stub = ReadWholeFile(project);
    const fs::path project_zip = folder / ParsePsxStub(stub, project.string(), project.stem().string());
    const fs::path files = project_zip.parent_path();
    const ZipArchive zip = ZipArchive::Open(project_zip);
    const AgisoftDocument doc = ParseAgisoftDocument(zip.Read("doc.xml", kMaxDocumentBytes), project_zip.string() + ":doc.xml");
    if (doc.chunk_paths.empty()) ThrowIn(project_zip, "lists no chunk archives");
    p.layout = "psx (nested archives)";
    const auto file = [&](const std::string& member) {
      if (!IsSafeMemberName(member)) ThrowIn(project_zip, StrCat("path '", member, "' leaves the project"));
      return files / member;
    };
    const ProjectTree tree{[&](const std::string& m) { std::error_code e; return fs::is_regular_file(file(m), e); },
                           [&](const std::string& m) { return ZipArchive::Open(file(m), &zip); },
                           [&](const std::string& m) { return ReadWholeFile(file(m)); },
                           [&](const std::string& m) { return file(m).string(); }};
    LoadNested(doc, chunk_id, project_zip.string(), files, tree, p);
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
