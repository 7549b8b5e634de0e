// The lumigraph blend in the browser (GLSL ES 3.00, `ulr export-web`): the shared
// weights and blend (lumigraph_weights.glsl, lumigraph_blend.glsl, prepended as the
// native renderer prepends them) over every view, drawn forward as the proxy is
// rasterized (WebGL2 renders float targets only with an extension), encoded to sRGB
// for the canvas (EncodeSrgb: srgb_encode.glsl, prepended after the blend).
in vec3 v_position;
in vec3 v_normal;

uniform sampler2D u_views;        // the cameras table: 8 RGBA32F texels per view
uniform sampler2DArray u_depths;  // DEPTH_COMPONENT32F layers: camera-frame z / u_depth_far
uniform float u_depth_far;        // beyond every depth a map can hold (the clear value's z)

out vec4 o_color;  // sRGB-encoded colour, opaque

View LoadView(int i) {
  View v;
  v.cam_from_local = mat4(texelFetch(u_views, ivec2(0, i), 0), texelFetch(u_views, ivec2(1, i), 0),
                          texelFetch(u_views, ivec2(2, i), 0), texelFetch(u_views, ivec2(3, i), 0));
  v.intrinsics = texelFetch(u_views, ivec2(4, i), 0);
  v.image = texelFetch(u_views, ivec2(5, i), 0);
  v.layer = texelFetch(u_views, ivec2(6, i), 0);
  v.center = texelFetch(u_views, ivec2(7, i), 0);
  return v;
}
float StoredDepth(int i, vec2 uv) { return textureLod(u_depths, vec3(uv, float(i)), 0.0).r * u_depth_far; }
// No tile lists in the browser (ULR_SELECTION 0): never called.
int ListedView(int entry) { return entry; }
float ListedLogRest(int entry) { return kNegativeHuge; }

void main() {
  vec4 c = ShadeEveryView(SurfaceAt(v_position, v_normal));
  o_color = vec4(EncodeSrgb(c.r), EncodeSrgb(c.g), EncodeSrgb(c.b), 1.0);
}
