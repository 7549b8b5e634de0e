// The sRGB encoding (IEC 61966-2-1) of a linear value, clamped to [0, 1], as the PNG
// writer does on the CPU (io/image/image.h: LinearToSrgb); for outputs that are not sRGB
// framebuffers: the viewer's window (present.frag) and the web page's canvas.
float EncodeSrgb(float v) {
  v = clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}
