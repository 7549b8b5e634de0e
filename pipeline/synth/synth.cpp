#include "pipeline/synth/synth.h"

#include <sstream>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "io/bundle/bundle.h"
#include "io/bundle/camera_json.h"
#include "io/colmap/colmap_model.h"
#include "io/core/atomic_directory.h"
#include "io/core/atomic_file.h"
#include "io/core/error.h"
#include "io/geometry/angles.h"
#include "io/geometry/camera_model.h"
#include "io/geometry/orbit.h"
#include "io/image/image.h"
#include "io/ply/ply.h"
#include "pipeline/progress.h"
#include "pipeline/synth/capture_pattern.h"
#include "pipeline/synth/mask_errors.h"
#include "pipeline/synth/photo_formation.h"
#include "pipeline/synth/synthetic_objects.h"
#include "render/context/headless_context.h"
#include "render/gl/offscreen_target.h"
#include "render/synthetic/synthetic_scene_renderer.h"
#include "pipeline/provenance.h"

namespace ulr {
namespace fs = std::filesystem;
using Eigen::Vector3d;
// ordered: scene.json reads top-down in a human order.
using json = nlohmann::ordered_json;

namespace {

// Camera distance in object radii: the object fills most of the frame from every ring.
constexpr double kCameraDistanceInRadii = kOrbitDistanceInRadii;

uint64_t MixSeed(uint64_t seed, uint64_t stream, uint64_t index) {
  // SplitMix64 finalizer over a combination: independent, reproducible streams.
  uint64_t z = seed * 0x9E3779B97F4A7C15ull + stream * 0xBF58476D1CE4E5B9ull + index + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

struct ObjectFrame {
  Vector3d center;
  double radius;
};

ObjectFrame BoundingSphere(const TriangleMesh& mesh) {
  const Aabb box = BoundingBox(mesh);
  ObjectFrame frame{0.5 * (box.min + box.max), 0.0};
  for (const Vector3d& v : mesh.vertices) frame.radius = std::max(frame.radius, (v - frame.center).norm());
  return frame;
}

Vector3d StationEye(const CaptureStation& s, const ObjectFrame& object) {
  const double az = s.azimuth_deg * kDegree, el = s.elevation_deg * kDegree;
  const double d = kCameraDistanceInRadii * object.radius * s.distance_scale;
  return object.center + d * Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                      std::sin(el));
}

// The lens's coefficients at strength 1: a typical mild barrel lens.
CameraIntrinsics PhotoIntrinsics(const std::string& distortion, double strength, int width,
                                 int height, double focal) {
  // A principal point slightly off centre, as real cameras have.
  const double cx = 0.5 * width + 0.006 * width, cy = 0.5 * height - 0.004 * height;
  const double k = strength;
  CameraIntrinsics c;
  c.width = width;
  c.height = height;
  if (distortion == "none") {
    c.model = CameraModelId::kPinhole;
    c.params = {focal, focal, cx, cy};
  } else if (distortion == "simple_radial") {
    c.model = CameraModelId::kSimpleRadial;
    c.params = {focal, cx, cy, -0.08 * k};
  } else if (distortion == "radial") {
    c.model = CameraModelId::kRadial;
    c.params = {focal, cx, cy, -0.08 * k, 0.02 * k};
  } else if (distortion == "opencv") {
    c.model = CameraModelId::kOpenCV;
    c.params = {focal, focal, cx, cy, -0.08 * k, 0.02 * k, 0.0008 * k, -0.0005 * k};
  } else if (distortion == "full_opencv") {
    c.model = CameraModelId::kFullOpenCV;
    c.params = {focal, focal, cx, cy, -0.08 * k, 0.02 * k, 0.0008 * k, -0.0005 * k,
                0.004 * k, 0.0, 0.0, 0.0};
  } else {
    throw Error(StrCat("--distortion: unknown lens '", distortion,
                       "' (none, simple_radial, radial, opencv, full_opencv)"));
  }
  return c;
}

// Three lamps fixed in the room: a warm key light, a cool fill and a top light (seed
// paper: "a few stronger lights ... to catch that sheen").
std::vector<PointLight> MakeRoomLights(const ObjectFrame& object) {
  struct Lamp {
    double azimuth, elevation, distance_in_radii, irradiance;
    Vector3d color;
  };
  const Lamp lamps[] = {{35.0, 35.0, 3.5, 2.6, {1.0, 0.93, 0.82}},
                        {165.0, 10.0, 4.0, 0.9, {0.82, 0.9, 1.0}},
                        {280.0, 70.0, 3.0, 1.4, {1.0, 1.0, 1.0}}};
  std::vector<PointLight> lights;
  for (const Lamp& lamp : lamps) {
    const double az = lamp.azimuth * kDegree, el = lamp.elevation * kDegree;
    const double d = lamp.distance_in_radii * object.radius;
    const Vector3d direction(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    // Intensity that gives the lamp's irradiance at the object: E = I / d^2.
    lights.push_back({object.center + d * direction, lamp.irradiance * d * d * lamp.color});
  }
  return lights;
}

// Orbit: the camera walks around, the object and the room stay put (a true light field).
// Turntable: the camera and lamps stay in the room and the object turns under them by the
// station's azimuth, so in the object frame the room turns with the camera's azimuth.
Rigid3 RoomFromObject(const std::string& mode, const CaptureStation& station,
                      const ObjectFrame& object) {
  if (mode != "turntable") return Rigid3{};
  Rigid3 room_from_object;
  room_from_object.rotation =
      Eigen::AngleAxisd(-station.azimuth_deg * kDegree, Vector3d::UnitZ()).toRotationMatrix();
  room_from_object.translation = object.center - room_from_object.rotation * object.center;
  return room_from_object;
}

std::vector<PointLight> LightsInObjectFrame(const std::vector<PointLight>& room_lights,
                                            const Rigid3& room_from_object) {
  const Rigid3 object_from_room = Inverse(room_from_object);
  std::vector<PointLight> lights = room_lights;
  for (PointLight& light : lights) light.position = object_from_room * light.position;
  return lights;
}

std::string NumberedName(const char* prefix, size_t index) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%s%03zu", prefix, index);
  return buffer;
}


json OptionsJson(const SynthOptions& o) {
  // Everything that shapes the output, and nothing that does not (not the output path,
  // not --force), so the same options give byte-identical files.
  json fiducials = json::array();
  for (const Vector3d& f : o.fiducials) fiducials.push_back(VectorJson(f));
  json j = {{"preset", o.preset},       {"object", o.object},
          {"mode", o.mode},           {"seed", o.seed},
          {"width", o.width},         {"height", o.height},
          {"supersampling", o.supersampling}, {"test_views", o.test_views},
          {"distortion", o.distortion}, {"distortion_strength", o.distortion_strength},
          {"noise", o.noise},         {"exposure_jitter", o.exposure_jitter},
          {"background", o.background}, {"image_format", o.image_format},
          {"photo_masks", o.photo_masks},
          {"fiducials", fiducials},   {"fiducial_radius", o.fiducial_radius}};
  // Options added since, only where used: the same options still give the same bytes as
  // the versions before them.
  if (o.white_balance_jitter > 0.0) j["white_balance_jitter"] = o.white_balance_jitter;
  if (o.vignetting != 0.0) j["vignetting"] = o.vignetting;
  return j;
}

void LinkOrCopy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (ec) fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

// What one shot produces after the lens and the sensor.
struct DevelopedShot {
  Image photo;  // sRGB-encoded RGB
  Image mask;   // 0/1
};

// Takes the shot at a capture station: places camera, lamps and room for the capture
// mode, renders through a lens and develops the result.
class ShotDeveloper {
 public:
  ShotDeveloper(SyntheticSceneRenderer& renderer, const SyntheticShot& base,
                const ObjectFrame& frame, std::string mode, std::vector<PointLight> room_lights)
      : renderer_(renderer),
        base_(base),
        frame_(frame),
        mode_(std::move(mode)),
        room_lights_(std::move(room_lights)) {}

  Rigid3 CamFromObject(const CaptureStation& station) const {
    return LookAt(StationEye(station, frame_), frame_.center, Vector3d::UnitZ());
  }

  DevelopedShot Develop(const LensResampler& lens, const CaptureStation& station,
                        const SensorResponse& sensor) {
    const Rigid3 room_from_object = RoomFromObject(mode_, station, frame_);
    SyntheticShot shot = base_;
    shot.camera = lens.render_camera;
    shot.cam_from_object = CamFromObject(station);
    shot.lights = LightsInObjectFrame(room_lights_, room_from_object);
    shot.room_from_object = room_from_object.rotation;
    const Image radiance = ResampleToPhoto(renderer_.Render(shot), lens);
    return {DevelopPhoto(radiance, sensor), CoverageMask(radiance)};
  }

 private:
  SyntheticSceneRenderer& renderer_;
  SyntheticShot base_;
  ObjectFrame frame_;
  std::string mode_;
  std::vector<PointLight> room_lights_;
};

ColmapImage MakeColmapImage(size_t index, const std::string& file_name, const Rigid3& cam_from_object) {
  ColmapImage image;
  image.image_id = static_cast<uint32_t>(index + 1);
  image.camera_id = 1;
  image.name = file_name;
  image.SetCamFromWorld(cam_from_object);
  return image;
}

json StationJson(const std::string& name, const std::string& file, const std::string& mask,
                 const CaptureStation& s, const Rigid3& cam_from_object) {
  json j = {{"name", name},
            {"file", file},
            {"mask", mask},
            {"azimuth_deg", s.azimuth_deg},
            {"elevation_deg", s.elevation_deg},
            {"distance_scale", s.distance_scale}};
  j.update(PoseJson(cam_from_object));
  return j;
}

}  // namespace

void SynthOptions::Check() const {
  if (output.empty()) throw Error("synth: an output directory is required");
  FindCapturePreset(preset);
  const std::vector<std::string> objects = SyntheticObjectNames();
  if (std::find(objects.begin(), objects.end(), object) == objects.end()) {
    throw Error(StrCat("--object: unknown synthetic object '", object, "' (jug, stone, bowl or collar)"));
  }
  if (mode != "orbit" && mode != "turntable") {
    throw Error(StrCat("--mode: unknown capture mode '", mode, "' (orbit or turntable)"));
  }
  if (width < 0 || height < 0 || (width > 0 && width < 16) || width > 8192 || height > 8192) {
    throw Error("--width/--height: photo size must be between 16 and 8192 pixels");
  }
  if (supersampling < 0 || supersampling > 8) throw Error("--supersampling: must be 1..8");
  if (test_views < -1 || test_views > 1000) throw Error("--test-views: must be 0..1000");
  if (!(noise >= 0.0 && noise <= 0.5)) throw Error("--noise: sigma must be in [0, 0.5]");
  if (!(exposure_jitter >= 0.0 && exposure_jitter <= 3.0)) {
    throw Error("--exposure-jitter: must be in [0, 3] EV");
  }
  if (!(white_balance_jitter >= 0.0 && white_balance_jitter <= 1.0)) {
    throw Error("--white-balance-jitter: must be in [0, 1]");
  }
  if (!(vignetting >= -0.9 && vignetting <= 1.0)) throw Error("--vignetting: must be in [-0.9, 1]");
  if (!(std::abs(distortion_strength) <= 4.0)) {
    throw Error("--distortion-strength: must be in [-4, 4]");
  }
  if (background != "black" && background != "white" && background != "cluttered") {
    throw Error(StrCat("--background: unknown '", background, "' (black, white, cluttered)"));
  }
  if (image_format != "png" && image_format != "jpg") {
    throw Error(StrCat("--format: unknown '", image_format, "' (png or jpg)"));
  }
  if (photo_masks != "exact" && photo_masks != "realistic" && photo_masks != "none") {
    throw Error(StrCat("--photo-masks: unknown '", photo_masks, "' (exact, realistic, none)"));
  }
  if (fiducials.size() > 16) throw Error("synth: at most 16 fiducials");
  PhotoIntrinsics(distortion, distortion_strength, 64, 48, 50.0);  // validates the lens name
}

namespace {

// The capture's size: the options', else the preset's (a given width keeps its aspect).
struct CaptureSize {
  int width = 0;
  int height = 0;
  int supersampling = 1;
  int test_views = 0;
};

CaptureSize CaptureSizeOf(const SynthOptions& options, const CapturePreset& preset) {
  CaptureSize size;
  size.width = options.width > 0 ? options.width : preset.width;
  size.height = options.height > 0  ? options.height
                : options.width > 0 ? static_cast<int>(std::lround(1.0 * size.width * preset.height / preset.width))
                                    : preset.height;
  size.supersampling = options.supersampling > 0 ? options.supersampling : preset.supersampling;
  size.test_views = options.test_views >= 0 ? options.test_views : preset.test_views;
  return size;
}

SyntheticLook LookOf(const SynthOptions& options, const ObjectFrame& frame) {
  SyntheticLook look;
  look.seed = static_cast<uint32_t>(MixSeed(options.seed, 1, 0));
  look.material = !options.fiducials.empty() ? SyntheticMaterial::kFiducials
                  : options.object == "stone"  ? SyntheticMaterial::kMatteStone
                  : options.object == "collar" ? SyntheticMaterial::kReliefGold
                                               : SyntheticMaterial::kPatinatedMetal;
  if (look.material == SyntheticMaterial::kReliefGold) {
    look.roughness = 0.12;  // polished
    look.metal_f0 = Eigen::Vector3d(1.00, 0.78, 0.34);  // gold
  }
  look.texture_scale = 3.0 / frame.radius;
  return look;
}

const char* MaterialName(SyntheticMaterial material) {
  switch (material) {
    case SyntheticMaterial::kPatinatedMetal: return "patinated_metal";
    case SyntheticMaterial::kMatteStone: return "matte_stone";
    case SyntheticMaterial::kReliefGold: return "relief_gold";
    case SyntheticMaterial::kFiducials: break;
  }
  return "fiducials";
}

// What every shot shares: the room's background, ambient light, the depth range.
SyntheticShot BaseShot(const SynthOptions& options, const ObjectFrame& frame, double camera_distance) {
  SyntheticShot base;
  base.near = 0.05 * frame.radius;
  base.far = 10.0 * camera_distance;
  base.background = options.background == "white" ? Vector3d(1, 1, 1) : Vector3d(0, 0, 0);
  base.cluttered_backdrop = options.background == "cluttered";
  base.ambient = Vector3d::Constant(0.03);
  base.fiducials = options.fiducials;
  base.fiducial_radius = options.fiducial_radius;
  return base;
}

// The object, its look, the room's lamps and the lenses every shot is taken with. Needs a
// current GL context for its whole life.
struct Studio {
  Studio(const SynthOptions& options, const CaptureSize& size)
      : object(MakeSyntheticObject(options.object)),
        frame(BoundingSphere(object)),
        look(LookOf(options, frame)),
        camera_distance(kCameraDistanceInRadii * frame.radius),
        support(MakeSyntheticSupport(options.object)),
        renderer(object, look, 4.0 * camera_distance, support),
        photo_camera(PhotoIntrinsics(options.distortion, options.distortion_strength, size.width, size.height,
                                     FramingFocal(size.width, size.height, kCameraDistanceInRadii))),
        pinhole(PinholeOf(photo_camera)),
        distorted(!IsPinhole(photo_camera)),
        photo_lens(MakeLensResampler(photo_camera, size.supersampling, MaxRenderTargetSize())),
        pinhole_lens(distorted ? MakeLensResampler(AsPinholeIntrinsics(pinhole), size.supersampling, MaxRenderTargetSize())
                               : photo_lens),
        room_lights(options.fiducials.empty() ? MakeRoomLights(frame) : std::vector<PointLight>{}),
        developer(renderer, BaseShot(options, frame, camera_distance), frame, options.mode, room_lights) {}

  TriangleMesh object;
  ObjectFrame frame;
  SyntheticLook look;
  double camera_distance;
  TriangleMesh support;
  SyntheticSceneRenderer renderer;
  CameraIntrinsics photo_camera;  // the photos' lens (with its distortion)
  PinholeCamera pinhole;          // what a perfect undistortion gives
  bool distorted;
  LensResampler photo_lens, pinhole_lens;
  std::vector<PointLight> room_lights;
  ShotDeveloper developer;
};

// What the capture writes beside the photos: the ground-truth bundle and COLMAP models,
// and each shot's record for scene.json.
struct Capture {
  Bundle bundle;
  ColmapModel photos_model, test_model;
  json photos_json = json::array(), tests_json = json::array();
};

// The photo's mask as the options ask for it in photo_masks/ (none, the truth, or off by
// a drawn error), and that error.
std::optional<MaskError> WritePhotoMask(const SynthOptions& options, size_t i, int width, const Image& truth,
                                        const fs::path& file) {
  if (options.photo_masks == "realistic") {
    MaskError error = DrawMaskError(options.seed, i, width);  // the cut lands where Apply puts it
    WriteImage(file, ApplyMaskError(truth, error));
    return error;
  }
  if (options.photo_masks == "exact") WriteImage(file, truth);
  return std::nullopt;
}

// The bundle's view of photo `name`: what a perfect undistortion would give (the same shot
// through an ideal pinhole lens, same exposure and noise level, noise drawn anew), else
// the photo itself, lossless, with the true mask.
void WriteBundleView(Studio& studio, const CaptureStation& s, size_t i, const SynthOptions& options,
                     const DevelopedShot& shot, SensorResponse sensor, const fs::path& root, const std::string& name) {
  const fs::path image = root / "bundle/images" / (name + ".png"), mask = root / "bundle/masks" / (name + ".png");
  const std::string ext = "." + options.image_format;
  if (studio.distorted) {
    sensor.noise_seed = MixSeed(options.seed, 4, i);
    const DevelopedShot ideal = studio.developer.Develop(studio.pinhole_lens, s, sensor);
    WriteImage(image, ideal.photo);
    WriteImage(mask, ideal.mask);
    return;
  }
  if (ext == ".png") {
    LinkOrCopy(root / "photos" / (name + ext), image);
  } else {
    WriteImage(image, shot.photo);  // the bundle stays lossless
  }
  if (options.photo_masks == "exact") {
    LinkOrCopy(root / "photo_masks" / (name + ".png"), mask);
  } else {
    WriteImage(mask, shot.mask);  // the bundle keeps the truth
  }
}

void TakePhotos(Studio& studio, const std::vector<CaptureStation>& stations, const SynthOptions& options, int width,
                const fs::path& root, Capture& capture) {
  const std::string ext = "." + options.image_format;
  std::mt19937_64 exposure_rng(MixSeed(options.seed, 2, 0));
  std::normal_distribution<double> exposure_ev(0.0, 1.0);
  // Its own stream and distribution (normal_distribution keeps a spare draw): the
  // exposures stay as they were.
  std::mt19937_64 white_balance_rng(MixSeed(options.seed, 5, 0));
  std::normal_distribution<double> white_balance_log(0.0, 1.0);
  Progress progress("synth: photos", stations.size());
  for (size_t i = 0; i < stations.size(); ++i) {
    const CaptureStation& s = stations[i];
    const std::string name = NumberedName("photo_", i);
    const double exposure = std::exp2(options.exposure_jitter * exposure_ev(exposure_rng));
    Vector3d white_balance = Vector3d::Ones();
    if (options.white_balance_jitter > 0.0) {
      for (int c = 0; c < 3; ++c) white_balance[c] = std::exp(options.white_balance_jitter * white_balance_log(white_balance_rng));
    }
    const SensorResponse sensor{exposure, white_balance, options.noise, MixSeed(options.seed, 3, i), options.vignetting};
    const DevelopedShot shot = studio.developer.Develop(studio.photo_lens, s, sensor);
    WriteImage(root / "photos" / (name + ext), shot.photo);
    const std::optional<MaskError> mask_error =
        WritePhotoMask(options, i, width, shot.mask, root / "photo_masks" / (name + ".png"));
    WriteBundleView(studio, s, i, options, shot, sensor, root, name);
    const Rigid3 cam_from_object = studio.developer.CamFromObject(s);
    capture.bundle.views.push_back({name, fs::path("images") / (name + ".png"), fs::path("masks") / (name + ".png"),
                                    studio.pinhole, cam_from_object});
    capture.photos_model.images[static_cast<uint32_t>(i + 1)] = MakeColmapImage(i, name + ext, cam_from_object);
    json p = StationJson(name, "photos/" + name + ext, "photo_masks/" + name + ".png", s, cam_from_object);
    if (options.photo_masks == "none") p["mask"] = nullptr;
    if (mask_error) {
      p["mask_error"] = {{"offset_px", mask_error->offset_px},
                         {"jitter_px", mask_error->jitter_px},
                         {"cut_radius_px", mask_error->cut_radius_px},
                         {"cut_center_px", {mask_error->cut_x, mask_error->cut_y}}};
    }
    p["ring"] = s.ring;
    p["exposure"] = exposure;
    if (options.white_balance_jitter > 0.0) p["white_balance"] = VectorJson(white_balance);
    p["turntable_deg"] = options.mode == "turntable" ? s.azimuth_deg : 0.0;
    capture.photos_json.push_back(p);
    progress.Advance();
  }
}

// Test views: an ideal pinhole camera, noise-free, nominal exposure: the reference a
// perfect lumigraph would reproduce. The bundle holds them as held-out views.
void TakeTestViews(Studio& studio, const std::vector<CaptureStation>& tests, const fs::path& root, Capture& capture) {
  Progress progress("synth: test views", tests.size());
  fs::create_directories(root / "bundle/heldout/masks");
  for (size_t i = 0; i < tests.size(); ++i) {
    const CaptureStation& s = tests[i];
    const std::string name = NumberedName("test_", i);
    const DevelopedShot shot = studio.developer.Develop(studio.pinhole_lens, s, SensorResponse{});
    const fs::path image = fs::path("test/images") / (name + ".png");
    const fs::path mask = fs::path("test/masks") / (name + ".png");
    WriteImage(root / image, shot.photo);
    WriteImage(root / mask, shot.mask);
    const fs::path heldout_image = fs::path("heldout") / (name + ".png");
    const fs::path heldout_mask = fs::path("heldout/masks") / (name + ".png");
    LinkOrCopy(root / image, root / "bundle" / heldout_image);
    LinkOrCopy(root / mask, root / "bundle" / heldout_mask);
    const Rigid3 cam_from_object = studio.developer.CamFromObject(s);
    capture.bundle.heldout_views.push_back({name, heldout_image, heldout_mask, studio.pinhole, cam_from_object});
    capture.test_model.images[static_cast<uint32_t>(i + 1)] = MakeColmapImage(i, name + ".png", cam_from_object);
    capture.tests_json.push_back(StationJson(name, image.generic_string(), mask.generic_string(), s, cam_from_object));
    progress.Advance();
  }
}

// scene.json: the options, the object, the capture, the lens, the lamps, every shot, and
// where the files are.
json SceneJson(const SynthOptions& options, const CapturePreset& preset, const CaptureSize& size, const Studio& studio,
               const Capture& capture, const std::string& opengl) {
  json lights_json = json::array();
  for (const PointLight& l : studio.room_lights) {
    // Room frame: the object frame at turntable angle 0 (orbit: always).
    lights_json.push_back({{"position", VectorJson(l.position)}, {"intensity", VectorJson(l.intensity)}});
  }
  const ObjectFrame& frame = studio.frame;
  json scene = {{"format", "ulr-synthetic-scene"},
          {"version", 1},
          {"ulr_version", ULR_VERSION},
          {"opengl", opengl},
          {"options", OptionsJson(options)},
          {"object",
           {{"name", options.object},
            {"material", MaterialName(studio.look.material)},
            {"vertices", studio.object.vertices.size()},
            {"triangles", studio.object.faces.size()},
            {"support", studio.support.faces.empty() ? "none" : "a stand, outside the masks"},
            {"center", VectorJson(frame.center)},
            {"radius", frame.radius},
            {"up", VectorJson(Vector3d::UnitZ())}}},
          {"capture",
           {{"preset", preset.name},
            {"mode", options.mode},
            {"camera_distance", studio.camera_distance},
            {"supersampling", size.supersampling},
            {"background", options.background},
            {"photo_masks", options.photo_masks},
            {"noise_sigma", options.noise},
            {"exposure_jitter_ev", options.exposure_jitter}}},
          {"camera",
           {{"model", std::string(CameraModelName(studio.photo_camera.model))},
            {"width", size.width},
            {"height", size.height},
            {"params", studio.photo_camera.params}}},
          {"lights", lights_json},
          {"photos", capture.photos_json},
          {"test_views", capture.tests_json},
          {"files",
           {{"photos", "photos/"},
            {"photo_masks", options.photo_masks == "none" ? json(nullptr) : json("photo_masks/")},
            {"cameras_gt", "colmap_gt/"},
            {"mesh_gt", "mesh_gt.ply"},
            {"bundle", "bundle/"},
            {"test_images", "test/images/"},
            {"test_masks", "test/masks/"},
            {"test_cameras", "test/colmap/"}}},
          {"conventions",
           "object frame = world frame, z up; cameras x right, y down, z forward; x_cam = R x + t; "
           "pixel centres at +0.5 (COLMAP)"}};
  // Only where used: scenes without it keep their bytes.
  if (options.vignetting != 0.0) {
    scene["capture"]["vignetting"] = {
        {"k", options.vignetting},
        {"model", "photo radiance times 1 + k (r / R)^2: r from the image centre, R half its diagonal"}};
  }
  return scene;
}

void CreateSceneFolders(const SynthOptions& options, const fs::path& root) {
  if (options.photo_masks != "none") fs::create_directories(root / "photo_masks");
  for (const char* dir : {"photos", "colmap_gt", "bundle/images", "bundle/masks", "test/images", "test/masks", "test/colmap"}) {
    fs::create_directories(root / dir);
  }
}

}  // namespace

SynthSummary RunSynth(const SynthOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  const CapturePreset& preset = FindCapturePreset(options.preset);
  const CaptureSize size = CaptureSizeOf(options, preset);
  AtomicDirectory out(options.output, {options.force, {"scene.json"}});
  const fs::path root = out.staging();
  CreateSceneFolders(options, root);

  HeadlessContext context;
  Progress setup("synth: setting up", 1);
  Studio studio(options, size);
  setup.Advance();
  const std::vector<CaptureStation> stations = PhotoStations(preset.rings);
  const std::vector<CaptureStation> tests = TestStations(preset.rings, size.test_views, options.seed);
  Capture capture;
  capture.bundle.scene = {studio.frame.center, studio.frame.radius, Vector3d::UnitZ()};
  capture.bundle.mesh = studio.object;
  capture.photos_model.cameras[1] = {1, studio.photo_camera};
  capture.test_model.cameras[1] = {1, AsPinholeIntrinsics(studio.pinhole)};
  TakePhotos(studio, stations, options, size.width, root, capture);
  TakeTestViews(studio, tests, root, capture);

  WriteColmapText(capture.photos_model, root / "colmap_gt");
  WriteColmapText(capture.test_model, root / "test/colmap");
  WritePly(root / "mesh_gt.ply", studio.object);
  // The photos are rendered: the GL driver is the "camera" that made them.
  capture.bundle.provenance =
      CommandProvenance("ulr synth", {}, OptionsJson(options).dump(), {{"opengl", context.Description()}});
  WriteBundle(capture.bundle, root / "bundle");
  WriteFileAtomically(root / "scene.json", SceneJson(options, preset, size, studio, capture, context.Description()).dump(2) + "\n");

  SynthSummary summary;
  summary.output = out.destination();
  summary.photos = static_cast<int>(stations.size());
  summary.test_views = static_cast<int>(tests.size());
  summary.width = size.width;
  summary.height = size.height;
  summary.gl_description = context.Description();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.Commit();
  return summary;
}

std::string FormatSynthSummary(const SynthSummary& s) {
  std::ostringstream out;
  out << "wrote " << s.output.string() << ": " << s.photos << " photos and " << s.test_views << " test views at "
      << s.width << "x" << s.height << " in " << s.seconds << " s (" << s.gl_description << ")\n";
  return out.str();
}

}  // namespace ulr
