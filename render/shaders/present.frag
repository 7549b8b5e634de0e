// Shows a linear float image in a window: flips rows (the image is stored top row
// first) and encodes sRGB (IEC 61966-2-1), as the PNG writer does on the CPU. An image
// smaller than the window (`ulr view` while the camera moves) is stretched bilinearly;
// one of the window's size is copied texel for texel.
uniform sampler2D u_image;
uniform vec2 u_window;  // the window's framebuffer size, pixels
out vec4 o_color;

// EncodeSrgb comes from srgb_encode.glsl, prepended at link.

void main() {
  ivec2 size = textureSize(u_image, 0);
  vec3 linear;
  if (ivec2(u_window) == size) {
    ivec2 texel = ivec2(gl_FragCoord.x, float(size.y) - gl_FragCoord.y);
    linear = texelFetch(u_image, clamp(texel, ivec2(0), size - 1), 0).rgb;
  } else {
    vec2 uv = vec2(gl_FragCoord.x, u_window.y - gl_FragCoord.y) / u_window;
    linear = textureLod(u_image, uv, 0.0).rgb;
  }
  o_color = vec4(EncodeSrgb(linear.r), EncodeSrgb(linear.g), EncodeSrgb(linear.b), 1.0);
}
