// Shows a linear float image in a window: flips rows (the image is stored top row
// first) and encodes sRGB (IEC 61966-2-1), as the PNG writer does on the CPU.
uniform sampler2D u_image;
out vec4 o_color;

float EncodeSrgb(float v) {
  v = clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

void main() {
  ivec2 size = textureSize(u_image, 0);
  ivec2 texel = ivec2(gl_FragCoord.x, float(size.y) - gl_FragCoord.y);
  vec3 linear = texelFetch(u_image, clamp(texel, ivec2(0), size - 1), 0).rgb;
  o_color = vec4(EncodeSrgb(linear.r), EncodeSrgb(linear.g), EncodeSrgb(linear.b), 1.0);
}
