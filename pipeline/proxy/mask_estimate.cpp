#include "pipeline/proxy/mask_estimate.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <mutex>
#include <unordered_set>

#include <opencv2/imgproc.hpp>

#include "io/core/error.h"
#include "io/core/format.h"
#include "io/core/statistics.h"
#include "io/geometry/camera_model.h"
#include "io/image/image.h"
#include "pipeline/progress.h"
#include "pipeline/proxy/parallel_for.h"

namespace ulr {
namespace fs = std::filesystem;

namespace {

// Fewer object points in view than this outline nothing worth a colour model.
constexpr size_t kMinPointsInView = 12;
// GrabCut needs background pixels to fit its model to; fewer than this share of the
// photo (the object fills the frame) and the points' outline is the mask.
constexpr double kMinBackgroundShare = 0.02;
// Unseen pieces of object under this share of the largest piece are dropped; holes
// under this share of the object's area are filled (see the functions).
constexpr double kSpeckShare = 0.05;
constexpr double kHoleShare = 0.01;

cv::Mat ToBgr8(const Image& photo) {
  cv::Mat out(photo.height, photo.width, CV_8UC3);
  for (int y = 0; y < photo.height; ++y) {
    for (int x = 0; x < photo.width; ++x) {
      cv::Vec3b& pixel = out.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) {
        const float v = photo.at(x, y, std::min(c, photo.channels - 1));
        pixel[c] = static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
      }
    }
  }
  return out;
}

// What the reconstruction says about one photo, in working-size pixels.
struct PhotoSeeds {
  std::vector<cv::Point> object_outline;  // every object point in front of the camera
  std::vector<cv::Point> object_seen;     // object points this photo saw (its features)
  std::vector<cv::Point> room_seen;       // room points this photo saw
};

PhotoSeeds SeedsOf(const ColmapImage& image, const CameraIntrinsics& camera,
                   const std::vector<Eigen::Vector3d>& object_points, const std::unordered_set<uint64_t>& object,
                   const std::unordered_set<uint64_t>& room, cv::Size size) {
  // Working size over the photo's, per axis (the sizes were rounded).
  const double sx = size.width / static_cast<double>(camera.width);
  const double sy = size.height / static_cast<double>(camera.height);
  PhotoSeeds seeds;
  const auto to_pixel = [&](const Eigen::Vector2d& colmap_xy) {
    // COLMAP's pixel coordinates put (0, 0) at the corner of the first pixel, so they
    // scale with the photo and floor to the pixel's index.
    return cv::Point(static_cast<int>(std::floor(colmap_xy.x() * sx)),
                     static_cast<int>(std::floor(colmap_xy.y() * sy)));
  };
  const cv::Rect frame({0, 0}, size);
  const Rigid3 cam_from_world = image.CamFromWorld();
  for (const Eigen::Vector3d& x : object_points) {
    const Eigen::Vector3d in_cam = cam_from_world * x;
    if (!(in_cam.z() > 0)) continue;
    const cv::Point p = to_pixel(ImageFromCamera(camera, in_cam));
    if (frame.contains(p)) seeds.object_outline.push_back(p);
  }
  for (const ColmapPoint2D& feature : image.points2D) {
    const cv::Point p = to_pixel(feature.xy);
    if (!frame.contains(p)) continue;
    if (object.count(feature.point3D_id)) seeds.object_seen.push_back(p);
    else if (room.count(feature.point3D_id)) seeds.room_seen.push_back(p);
  }
  return seeds;
}

struct SegmentedPhoto {
  cv::Mat object;  // 255 object, 0 background, working size
  double hull_share = 0.0;
  bool seeded_only = false;
};

// Pieces of object where the photo saw no object point and much smaller than the
// largest piece are background the colour models took (a dot on the wall beside the
// outline); a piece with a point on it, such as a handle cut off by a highlight, stays.
void DropUnseenSpecks(cv::Mat& object, const std::vector<cv::Point>& object_seen) {
  cv::Mat components, stats, centroids;
  const int count = cv::connectedComponentsWithStats(object, components, stats, centroids, 8);
  if (count <= 2) return;  // background and at most one piece
  std::vector<char> seen(static_cast<size_t>(count), 0);
  for (const cv::Point& p : object_seen) seen[static_cast<size_t>(components.at<int>(p))] = 1;
  int largest = 0;
  for (int c = 1; c < count; ++c) largest = std::max(largest, stats.at<int>(c, cv::CC_STAT_AREA));
  for (int c = 1; c < count; ++c) {
    if (!seen[static_cast<size_t>(c)] && stats.at<int>(c, cv::CC_STAT_AREA) < largest * kSpeckShare) {
      object.setTo(0, components == c);
    }
  }
}

// Holes in the object much smaller than it, with no room point seen through them, are
// object the colour models lost (a highlight, a dot like the wall's); the hole inside a
// handle is larger, and the photo sees the room through it.
void FillSmallHoles(cv::Mat& object, const std::vector<cv::Point>& room_seen) {
  cv::Mat background = object == 0;
  cv::Mat components, stats, centroids;
  const int count = cv::connectedComponentsWithStats(background, components, stats, centroids, 4);
  std::vector<char> open(static_cast<size_t>(count), 0);
  for (const cv::Point& p : room_seen) open[static_cast<size_t>(components.at<int>(p))] = 1;
  const double limit = kHoleShare * cv::countNonZero(object);
  for (int c = 1; c < count; ++c) {
    const int x = stats.at<int>(c, cv::CC_STAT_LEFT), y = stats.at<int>(c, cv::CC_STAT_TOP);
    const int w = stats.at<int>(c, cv::CC_STAT_WIDTH), h = stats.at<int>(c, cv::CC_STAT_HEIGHT);
    const bool touches_border = x == 0 || y == 0 || x + w == object.cols || y + h == object.rows;
    if (!touches_border && !open[static_cast<size_t>(c)] && stats.at<int>(c, cv::CC_STAT_AREA) < limit) {
      object.setTo(255, components == c);
    }
  }
}

// GrabCut's labels from the seeds: sure background far outside the points' outline and
// where the photo saw the room, probable background in the margin, probable object
// inside the outline, sure object where the photo saw the object.
SegmentedPhoto Segment(const cv::Mat& bgr, const PhotoSeeds& seeds, const MaskEstimateOptions& options) {
  SegmentedPhoto out;
  out.object = cv::Mat::zeros(bgr.size(), CV_8U);
  if (seeds.object_outline.size() < kMinPointsInView) {
    out.object.setTo(255);  // no evidence: carve nothing, gate nothing
    out.seeded_only = true;
    return out;
  }
  std::vector<cv::Point> hull;
  cv::convexHull(seeds.object_outline, hull);
  cv::Mat inside = cv::Mat::zeros(bgr.size(), CV_8U);
  cv::fillConvexPoly(inside, hull, 255);
  const cv::Rect box = cv::boundingRect(hull);
  const int margin = std::max(2, static_cast<int>(std::lround(options.hull_margin * std::max(box.width, box.height))));
  cv::Mat widened;
  cv::dilate(inside, widened, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * margin + 1, 2 * margin + 1}));
  const double sure_background = 1.0 - cv::countNonZero(widened) / static_cast<double>(bgr.total());
  if (sure_background < kMinBackgroundShare) {
    out.object = inside;
    out.hull_share = 1.0;
    out.seeded_only = true;
    return out;
  }
  cv::Mat labels(bgr.size(), CV_8U, cv::Scalar(cv::GC_BGD));
  labels.setTo(cv::GC_PR_BGD, widened);
  labels.setTo(cv::GC_PR_FGD, inside);
  for (const cv::Point& p : seeds.room_seen) labels.at<uint8_t>(p) = cv::GC_BGD;
  for (const cv::Point& p : seeds.object_seen) labels.at<uint8_t>(p) = cv::GC_FGD;
  cv::Mat background_model, object_model;
  if (options.iterations > 0) {
    cv::grabCut(bgr, labels, cv::Rect(), background_model, object_model, options.iterations,
                cv::GC_INIT_WITH_MASK);
  }
  // Labels 1 (sure) and 3 (probable) are object.
  cv::Mat object_bit;
  cv::bitwise_and(labels, cv::Scalar(1), object_bit);
  out.object = object_bit * 255;
  DropUnseenSpecks(out.object, seeds.object_seen);
  FillSmallHoles(out.object, seeds.room_seen);
  out.hull_share = cv::countNonZero(out.object) / std::max(1.0, static_cast<double>(cv::countNonZero(inside)));
  return out;
}

Image FullSizeMask(const cv::Mat& object, int width, int height) {
  cv::Mat full = object;
  if (object.cols != width || object.rows != height) {
    cv::resize(object, full, {width, height}, 0, 0, cv::INTER_LINEAR);
  }
  Image mask(width, height, 1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) mask.at(x, y, 0) = full.at<uint8_t>(y, x) > 127 ? 1.0f : 0.0f;
  }
  return mask;
}


}  // namespace

std::string MaskEstimateOptions::Key() const {
  return StrCat("grabcut ", working_size, " ", iterations, " ", hull_margin, " seeds ", kMinPointsInView, " ",
                kMinBackgroundShare, " clean ", kSpeckShare, " ", kHoleShare);
}

std::string EstimatedMasks::Describe() const {
  std::string out = StrCat("estimated by GrabCut from the sparse points for ", photos, " photos (median ",
                           Fixed(100.0 * median_object_share, 1), "% of a photo, ",
                           Fixed(100.0 * median_hull_share, 0), "% of the points' outline)");
  if (seeded_only > 0) out += StrCat("; ", seeded_only, " from the points alone (too few in view, or no room around)");
  return out;
}

EstimatedMasks EstimateObjectMasks(const ColmapModel& model, const fs::path& photos,
                                   const std::vector<uint64_t>& object_ids, const std::vector<uint64_t>& room_ids,
                                   const fs::path& folder, const MaskEstimateOptions& options) {
  const std::unordered_set<uint64_t> object(object_ids.begin(), object_ids.end());
  const std::unordered_set<uint64_t> room(room_ids.begin(), room_ids.end());
  std::vector<Eigen::Vector3d> object_points;
  for (const uint64_t id : object_ids) object_points.push_back(model.points3D.at(id).xyz);
  std::vector<const ColmapImage*> images;
  for (const auto& [id, image] : model.images) images.push_back(&image);

  fs::create_directories(folder);
  std::vector<double> object_shares(images.size()), hull_shares(images.size());
  std::vector<char> seeded_only(images.size(), 0);
  Progress progress("estimating masks", images.size());
  std::mutex progress_mutex;
  ParallelFor(images.size(), options.threads, [&](size_t i) {
    const ColmapImage& image = *images[i];
    const CameraIntrinsics& camera = model.cameras.at(image.camera_id).intrinsics;
    const fs::path file = photos / image.name;
    const Image photo = ReadImage(file);
    if (photo.width != camera.width || photo.height != camera.height) {
      ThrowIn(file, StrCat("photo is ", photo.width, "x", photo.height, ", its camera ", camera.width, "x",
                           camera.height));
    }
    const double scale =
        std::min(1.0, options.working_size / static_cast<double>(std::max(photo.width, photo.height)));
    const int w = std::max(1, static_cast<int>(std::lround(photo.width * scale)));
    const int h = std::max(1, static_cast<int>(std::lround(photo.height * scale)));
    const cv::Mat bgr = ToBgr8(scale < 1.0 ? ResizeImage(photo, w, h) : photo);
    const PhotoSeeds seeds = SeedsOf(image, camera, object_points, object, room, bgr.size());
    const SegmentedPhoto segmented = Segment(bgr, seeds, options);
    const fs::path out = folder / (image.name + ".png");
    fs::create_directories(out.parent_path());
    WriteImage(out, FullSizeMask(segmented.object, photo.width, photo.height));
    object_shares[i] = cv::countNonZero(segmented.object) / static_cast<double>(segmented.object.total());
    hull_shares[i] = segmented.hull_share;
    seeded_only[i] = segmented.seeded_only;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    progress.Advance();
  });
  EstimatedMasks out;
  out.folder = folder;
  out.photos = images.size();
  out.seeded_only = static_cast<size_t>(std::count(seeded_only.begin(), seeded_only.end(), 1));
  out.median_object_share = Median(object_shares);
  out.median_hull_share = Median(hull_shares);
  return out;
}

std::optional<EstimatedMasks> EstimateObjectMasksWhereCamerasLook(const ColmapModel& model, const fs::path& photos,
                                                                  double max_error_px, const fs::path& folder,
                                                                  const MaskEstimateOptions& options) {
  const std::optional<LookedAtBall> ball = WhereCamerasLook(model);
  if (!ball) return std::nullopt;
  fs::remove_all(folder);
  const std::vector<uint64_t> reliable = ReliablePoints(model, max_error_px);
  const std::vector<uint64_t> object = PointsInBall(model, reliable, *ball);
  std::vector<uint64_t> room;
  std::set_difference(reliable.begin(), reliable.end(), object.begin(), object.end(), std::back_inserter(room));
  return EstimateObjectMasks(model, photos, object, room, folder, options);
}

}  // namespace ulr
