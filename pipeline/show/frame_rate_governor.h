// How large `ulr view` renders while the camera moves: the resolution that holds a
// target frame rate, learned from the frames just drawn; full resolution once the
// camera rests (one refined frame, then nothing is redrawn until something changes).
#pragma once

namespace ulr {

struct FrameRateGovernorOptions {
  double target_fps = 10.0;   // while moving; 0: always full resolution
  double min_scale = 0.125;   // the smallest share of the window's width and height drawn
  double rest_seconds = 0.25; // no input for this long: the camera rests, refine
};

class FrameRateGovernor {
 public:
  FrameRateGovernor() = default;
  explicit FrameRateGovernor(const FrameRateGovernorOptions& options) : options_(options) {}

  // Something changed the picture (the camera moved, a setting changed) at time `now` (s).
  void Changed(double now) {
    last_change_ = now;
    dirty_ = true;
  }
  // Whether a frame is due at `now`, and at what share of the window's size.
  bool FrameDue(double now) const { return dirty_ || (!refined_ && now - last_change_ >= options_.rest_seconds); }
  double ScaleFor(double now) const;
  // The frame drawn at `now` took `seconds` at `scale`.
  void Drawn(double now, double scale, double seconds);

  bool moving(double now) const { return now - last_change_ < options_.rest_seconds; }
  double moving_scale() const { return moving_scale_; }

 private:
  FrameRateGovernorOptions options_;
  double last_change_ = -1e9;
  bool dirty_ = true;      // a change not drawn yet
  bool refined_ = false;   // the last frame was drawn at full resolution after the change
  double moving_scale_ = 1.0;
};

}  // namespace ulr
