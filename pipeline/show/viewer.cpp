#include "pipeline/show/viewer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>

#include "io/bundle/bundle.h"
#include "io/bundle/camera_path.h"
#include "io/core/error.h"
#include "io/geometry/angles.h"
#include "io/geometry/orbit.h"
#include "io/image/image.h"
#include "pipeline/interrupt.h"
#include "pipeline/show/render_command.h"
#include "render/context/window_context.h"
#include "render/overlay/text_overlay.h"

namespace ulr {
namespace {


// The viewer's camera: an orbit around a target, plus the frame it was last snapped to.
struct OrbitState {
  Eigen::Vector3d target;
  double azimuth_deg = 0.0;
  double elevation_deg = 15.0;
  double distance = 1.0;
};

Rigid3 PoseOnOrbit(const OrbitState& o, const SceneFrame& scene) {
  return OrbitPose(o.target, scene.up, o.azimuth_deg, o.elevation_deg, o.distance);
}

// The orbit that passes through a camera pose looking at the scene centre's depth.
OrbitState OrbitThrough(const Rigid3& cam_from_local, const SceneFrame& scene) {
  const Eigen::Vector3d up = scene.up.normalized();
  const Eigen::Vector3d east = up.unitOrthogonal();
  const Eigen::Vector3d north = up.cross(east);
  const Eigen::Vector3d eye = CameraCenter(cam_from_local);
  OrbitState o;
  o.target = scene.center;
  const Eigen::Vector3d d = eye - o.target;
  o.distance = d.norm();
  o.elevation_deg = std::asin(std::clamp(d.normalized().dot(up), -1.0, 1.0)) / kDegree;
  o.azimuth_deg = std::atan2(d.dot(north), d.dot(east)) / kDegree;
  return o;
}

struct Viewer {
  const ViewerOptions& options;
  const Bundle& bundle;
  LumigraphRenderer& renderer;
  WindowContext& window;
  BlendSettings blend;
  OrbitState orbit{};
  bool frusta = false;
  bool snapped = false;      // showing a source view's exact camera
  Rigid3 snapped_pose{};
  PinholeCamera snapped_camera{};
  bool recording = false;
  std::vector<CameraPathFrame> recorded{};
  int screenshots = 0;
  double last_x = 0, last_y = 0;
  bool dragging_orbit = false, dragging_pan = false;
  FrameRateGovernor governor{};
  double Now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }

  PinholeCamera CurrentCamera() const {
    int w = 0, h = 0;
    window.FramebufferSize(w, h);
    if (snapped && snapped_camera.width == w && snapped_camera.height == h) return snapped_camera;
    const double f = FramingFocal(w, h, kOrbitDistanceInRadii);
    return {w, h, f, f, 0.5 * w, 0.5 * h};
  }
  Rigid3 CurrentPose() const { return snapped ? snapped_pose : PoseOnOrbit(orbit, bundle.scene); }

  void SnapToNearestView() {
    const Eigen::Vector3d eye = CameraCenter(CurrentPose());
    const Eigen::Vector3d dir = (eye - bundle.scene.center).normalized();
    size_t best = 0;
    double best_dot = -2;
    for (size_t i = 0; i < bundle.views.size(); ++i) {
      const double d = (CameraCenter(bundle.views[i].cam_from_local) - bundle.scene.center).normalized().dot(dir);
      if (d > best_dot) best_dot = d, best = i;
    }
    const BundleView& v = bundle.views[best];
    snapped = true;
    snapped_pose = v.cam_from_local;
    snapped_camera = v.camera;
    orbit = OrbitThrough(v.cam_from_local, bundle.scene);
    window.SetSize(v.camera.width, v.camera.height);
    std::fprintf(stderr, "view: snapped to %s\n", v.name.c_str());
  }

  void SaveScreenshot(const std::filesystem::path& requested) {
    const Image pixels = window.ReadPixels();
    std::filesystem::path path = requested;
    if (path.empty()) {
      char name[48];
      std::snprintf(name, sizeof name, "screenshot_%03d.png", screenshots++);
      path = name;
    }
    WriteImage(path, pixels);
    std::fprintf(stderr, "view: screenshot %s (these settings: ulr render %s OUT%s)\n", path.string().c_str(),
                 options.bundle.string().c_str(), BlendCommandLine(blend, options.load).c_str());
  }

  void ToggleRecording() {
    recording = !recording;
    if (recording) {
      recorded.clear();
      return;
    }
    const std::filesystem::path path = options.record.empty() ? "camera_path.json" : options.record;
    WriteCameraPath(path, recorded);
    std::fprintf(stderr, "view: recorded %zu frames to %s\n", recorded.size(), path.string().c_str());
  }

  void OnKey(char key) {
    governor.Changed(Now());
    switch (key) {
      case 'b': {
        const double budgets[] = {0.0, 0.001, 0.01, 0.05};
        size_t next = 0;
        for (size_t i = 0; i < 4; ++i) {
          if (blend.max_dropped_weight == budgets[i]) next = (i + 1) % 4;
        }
        blend.max_dropped_weight = budgets[next];
        break;
      }
      case 'm': blend.mode = static_cast<BlendMode>((static_cast<int>(blend.mode) + 1) % 3); break;
      case 'o': blend.occlusion = !blend.occlusion; break;
      case '+': blend.alpha = std::min(1e4, (blend.alpha > 0 ? blend.alpha : renderer.auto_alpha()) * 1.25); break;
      case '-': blend.alpha = std::max(1.0, (blend.alpha > 0 ? blend.alpha : renderer.auto_alpha()) / 1.25); break;
      case '0': blend.alpha = 0.0; break;
      case 'n': SnapToNearestView(); break;
      case 'f': frusta = !frusta; break;
      case 's': SaveScreenshot({}); break;
      case 'r': ToggleRecording(); break;
      case 'q':
      case '\x1b': window.RequestClose(); break;
      default: break;
    }
  }

  void OnButton(int button, bool pressed, bool shift, double x, double y) {
    dragging_orbit = button == 0 && pressed && !shift;
    dragging_pan = pressed && (button == 1 || shift);
    last_x = x;
    last_y = y;
  }

  void OnCursor(double x, double y) {
    const double dx = x - last_x, dy = y - last_y;
    if (dragging_orbit || dragging_pan) governor.Changed(Now());
    last_x = x;
    last_y = y;
    if (dragging_orbit) {
      snapped = false;
      orbit.azimuth_deg -= 0.3 * dx;
      orbit.elevation_deg = std::clamp(orbit.elevation_deg + 0.3 * dy, -89.0, 89.0);
    } else if (dragging_pan) {
      snapped = false;
      const Rigid3 pose = PoseOnOrbit(orbit, bundle.scene);
      const double scale = orbit.distance / FramingFocal(CurrentCamera().width, CurrentCamera().height,
                                                         kOrbitDistanceInRadii);
      const Eigen::Matrix3d local_from_cam = pose.rotation.transpose();
      orbit.target += local_from_cam * Eigen::Vector3d(-dx * scale, -dy * scale, 0.0);
    }
  }

  void OnScroll(double amount) {
    governor.Changed(Now());
    snapped = false;
    orbit.distance = std::clamp(orbit.distance * std::pow(0.9, amount), 0.05 * bundle.scene.radius,
                                50.0 * bundle.scene.radius);
  }

  std::string status{};  // the status line, shown on screen and in the title bar
  TextOverlay* overlay = nullptr;

  double drawn_scale = 1.0;  // share of the window's size the last frame was drawn at

  void UpdateTitle(double fps) {
    // The error bound: no pixel's colour is further than this from the exact blend's.
    char bound[64];
    if (blend.mode == BlendMode::kDiffuse || blend.selection_tile == 0) {
      std::snprintf(bound, sizeof bound, "every view");
    } else if (blend.mode == BlendMode::kBuehler || blend.max_dropped_weight == 0.0) {
      std::snprintf(bound, sizeof bound, "exact");
    } else {
      std::snprintf(bound, sizeof bound, "error <= %.3g", blend.max_dropped_weight);
    }
    char line[256];
    std::snprintf(line, sizeof line, "%s | alpha %.3g%s | occl. %s | %s | %d%% size | %.1f fps%s%s",
                  BlendModeName(blend.mode).c_str(), blend.alpha > 0 ? blend.alpha : renderer.auto_alpha(),
                  blend.alpha > 0 ? "" : " auto", blend.occlusion ? "on" : "off", bound,
                  static_cast<int>(std::lround(100.0 * drawn_scale)), fps, snapped ? " | source view" : "",
                  recording ? " | REC" : "");
    status = line;
    window.SetTitle("ulr view - " + status);
  }

  // Draws at `camera` scaled by `scale` (its principal point and focal length with it),
  // shown stretched to the camera's full size.
  void DrawFrame(const PinholeCamera& camera, const Rigid3& pose, double scale = 1.0) {
    const PinholeCamera drawn = ScaledCamera(camera, std::min(scale, 1.0), 16);
    drawn_scale = scale;
    renderer.Draw(drawn, pose, blend);
    if (frusta) renderer.DrawFrusta(drawn, pose);
    renderer.PresentToWindow(camera.width, camera.height);
    // The status line is for people, not for scripted screenshots of a played path.
    if (overlay != nullptr && options.play.empty()) overlay->Draw(status, camera.width, camera.height);
    if (recording) recorded.push_back({StrCat("frame_", recorded.size()), camera, pose});
  }
};

// `--orbit-frames`: the orbit a drag would make, timed frame by frame after a few frames
// that let the governor learn the scale.
void MeasureOrbit(Viewer& viewer, WindowContext& window, int frames) {
  constexpr int kWarmUp = 8;
  double seconds = 0.0, scale_sum = 0.0;
  for (int frame = 0; frame < kWarmUp + frames && !window.ShouldClose(); ++frame) {
    window.PollEvents();
    ThrowIfInterrupted();
    viewer.orbit.azimuth_deg += 3.0;
    const double start = viewer.Now();
    viewer.governor.Changed(start);
    const double scale = viewer.governor.ScaleFor(start);
    viewer.DrawFrame(viewer.CurrentCamera(), viewer.CurrentPose(), scale);
    window.SwapBuffers();
    const double took = viewer.Now() - start;
    viewer.governor.Drawn(start, scale, took);
    if (frame >= kWarmUp) {
      seconds += took;
      scale_sum += scale;
    }
  }
  const PinholeCamera camera = viewer.CurrentCamera();
  std::printf("orbit: %d frames in a %dx%d window at %.2f fps while moving, drawn at %.3g of its width and height\n", frames,
              camera.width, camera.height, frames / std::max(seconds, 1e-9), scale_sum / frames);
}

// Frames per second for the status line, read every half second, or at once when the
// camera has settled (the refined frame's rate, not the moving one's).
class FrameRateMeter {
 public:
  // Counts a frame; true when a new reading is in fps().
  bool Count(bool settled) {
    ++frames_;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed <= 0.5 && !settled) return false;
    fps_ = frames_ / std::max(elapsed, 1e-6);
    frames_ = 0;
    start_ = std::chrono::steady_clock::now();
    return true;
  }
  double fps() const { return fps_; }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  int frames_ = 0;
  double fps_ = 0.0;
};

}  // namespace

void ViewerOptions::Check() const {
  if (bundle.empty()) throw Error("view: a bundle is required");
  if (width < 16 || width > 16384 || height < 16 || height > 16384) throw Error("--width/--height: 16..16384");
  if (exit_after_play && play.empty()) throw Error("--exit: needs --play");
  if (!(target_fps >= 0.0 && target_fps <= 1000.0)) throw Error("--target-fps: 0 (off) to 1000");
  if (orbit_frames < 0) throw Error("--orbit-frames: must be >= 0");
  blend.Check();
  load.Check();
}

void RunViewer(const ViewerOptions& options) {
  options.Check();
  const Bundle bundle = ReadBundle(options.bundle);
  std::vector<CameraPathFrame> path;
  if (!options.play.empty()) path = ReadCameraPath(options.play);
  const int width = path.empty() ? options.width : path.front().camera.width;
  const int height = path.empty() ? options.height : path.front().camera.height;
  WindowContext window({width, height, "ulr view", true, path.empty()});
  LumigraphRenderer renderer(bundle, options.bundle, options.load);

  Viewer viewer{.options = options, .bundle = bundle, .renderer = renderer, .window = window, .blend = options.blend,
                .frusta = options.frusta};
  viewer.governor = FrameRateGovernor(FrameRateGovernorOptions{options.target_fps, 0.125, 0.25});
  viewer.orbit.target = bundle.scene.center;
  viewer.orbit.distance = kOrbitDistanceInRadii * bundle.scene.radius;
  TextOverlay overlay(14);
  if (overlay.available()) {
    viewer.overlay = &overlay;
  } else {
    std::fprintf(stderr, "view: no font for the on-screen status line (install fonts-dejavu-core); "
                         "the title bar shows it\n");
  }
  viewer.UpdateTitle(0.0);
  window.SetEvents({[&](char key) { viewer.OnKey(key); },
                    [&](int b, bool p, bool s, double x, double y) { viewer.OnButton(b, p, s, x, y); },
                    [&](double x, double y) { viewer.OnCursor(x, y); },
                    [&](double dy) { viewer.OnScroll(dy); }});

  if (options.orbit_frames > 0) {
    MeasureOrbit(viewer, window, options.orbit_frames);
    return;
  }
  size_t frame = 0;
  FrameRateMeter meter;
  while (!window.ShouldClose()) {
    window.PollEvents();
    ThrowIfInterrupted();  // Ctrl-C in the terminal closes the window, as Esc does
    if (!path.empty() && frame < path.size()) {
      // Replay: the path's own cameras, exactly (what `ulr render --cameras PATH` renders).
      viewer.DrawFrame(path[frame].camera, path[frame].cam_from_local);
      ++frame;
      if (frame == path.size() && options.exit_after_play) {
        viewer.SaveScreenshot(options.screenshot.empty() ? "screenshot.png" : options.screenshot);
        break;
      }
    } else {
      const double now = viewer.Now();
      if (!viewer.governor.FrameDue(now)) {
        // Nothing changed and the last frame is the refined one: no work until an event.
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      const double scale = viewer.governor.ScaleFor(now);
      viewer.DrawFrame(viewer.CurrentCamera(), viewer.CurrentPose(), scale);
      window.SwapBuffers();
      viewer.governor.Drawn(now, scale, viewer.Now() - now);
      if (meter.Count(!viewer.governor.moving(viewer.Now()))) viewer.UpdateTitle(meter.fps());
      continue;
    }
    window.SwapBuffers();
    if (meter.Count(false)) viewer.UpdateTitle(meter.fps());
  }
  if (viewer.recording) viewer.ToggleRecording();  // never lose a recording on quit
}

}  // namespace ulr
