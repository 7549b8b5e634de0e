// Unstructured lumigraph rendering, per pixel over all source views.
//
// Weights (u_mode):
//  0 improved — Berrier et al., "Improved Appearance Rendering for Photogrammetrically
//    Acquired 3D Models", section IV: w = c^a / (1 - c^a), c the cosine
//    between (C_i - p) and (D - p); all views; evaluated in the log domain.
//  1 buehler  — Buehler et al. 2001: penalty = angle, thresh = the k-th smallest penalty,
//    w = 1/penalty - 1/thresh for the views below it.
//  2 diffuse  — view-independent: the improved weight with c taken against the surface
//    normal instead of the viewer: the flat texture photogrammetry exports (Berrier et al., Fig. 1).
// A view gets no weight where p falls outside its image, behind it, outside its mask,
// or where its depth map shows a closer surface (tolerance grows with depth and slope).
// 1 - c comes from the half-angle, |u - v|^2 / 2, with no cancellation; normalization
// is an online log-sum-exp, so no weight underflows or overflows for a in [1, 1e4].
in vec3 v_position;
in vec3 v_normal;

struct View {
  mat4 cam_from_local;
  vec4 intrinsics;  // fx, fy, cx, cy in the view's pixels
  vec4 image;       // width, height in pixels; unused
  vec4 layer;       // uv = pixel * layer.xy; layer.z: angle of one depth texel (radians)
  vec4 center;      // camera centre, local frame
};
layout(std430, binding = 0) readonly buffer Views { View views[]; };

uniform int u_view_count;
uniform sampler2DArray u_colors;  // sRGB layers (decoded to linear); alpha = mask
uniform sampler2DArray u_depths;  // camera-frame depth per view
uniform vec3 u_eye;               // viewer position D, local frame
uniform int u_mode;
uniform float u_alpha;
uniform int u_k;
uniform bool u_occlusion;
uniform float u_depth_epsilon;    // relative depth tolerance
uniform int u_fallback;           // 0 nearest unoccluded view, 1 mesh colour, 2 transparent
uniform float u_border_fade;
uniform float u_viewer_focal;     // the output camera's focal length, pixels      // fade width, fraction of the image's short side

out vec4 o_color;  // linear colour; alpha 1 where the proxy is drawn (0: transparent fallback)

const float kNegativeHuge = -3.0e38;
// 1 - c below which two directions are the same up to float rounding of normalize()
// (an angle of 1.4e-5 rad): the view is then used alone (epipole consistency).
const float kEpipole = 1e-10;

// Log1p, Expm1 and LogImprovedWeight come from lumigraph_weights.glsl, prepended at link.

struct Sample {
  bool valid;
  vec4 color;
  float h;     // 1 - c against the reference direction, from the half-angle
  float fade;
};

// Looks view i up at p: valid when p is in front, inside the image, unmasked and
// (with occlusion) not behind a closer surface. `footprint`: the size of one output
// pixel at p, in world units across the ray.
Sample LookUp(int i, vec3 p, vec3 n, vec3 reference, float footprint) {
  Sample s;
  s.valid = false;
  View v = views[i];
  vec3 x = (v.cam_from_local * vec4(p, 1.0)).xyz;
  if (x.z <= 0.0) return s;
  vec2 pixel = v.intrinsics.xy * (x.xy / x.z) + v.intrinsics.zw;
  vec2 size = v.image.xy;
  if (any(lessThan(pixel, vec2(0.0))) || any(greaterThan(pixel, size))) return s;
  vec2 uv = pixel * v.layer.xy;
  vec3 to_camera = normalize(v.center.xyz - p);
  s.h = 0.5 * dot(to_camera - reference, to_camera - reference);
  // At the epipole the view looks along the viewer's own ray: what the viewer sees,
  // it sees. Skipping the test there keeps a source view exact at depth edges.
  if (u_occlusion && !(u_mode != 2 && s.h <= kEpipole)) {
    float stored = textureLod(u_depths, vec3(uv, float(i)), 0.0).r;
    // A depth texel spans x.z * texel_angle across; on a surface tilted by theta from
    // the ray, depth changes by that times tan(theta) per texel.
    float cos_theta = max(abs(dot(n, to_camera)), 0.05);
    float tan_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0)) / cos_theta;
    float tolerance = x.z * (u_depth_epsilon + 2.0 * v.layer.z * tan_theta);
    if (x.z > stored + tolerance) return s;
  }
  // Mip level from the footprint in this view's texels. Not from screen derivatives:
  // they are undefined in this non-uniform loop and explode at depth edges, where a
  // 2x2 quad straddles two surfaces.
  float texels = footprint / (x.z * v.layer.z);
  s.color = textureLod(u_colors, vec3(uv, float(i)), log2(max(texels, 1.0)));
  if (s.color.a <= 0.0) return s;
  // Fade towards the image border, so views enter and leave without seams.
  vec2 inside = min(pixel, size - pixel);
  float fade_width = max(u_border_fade * min(size.x, size.y), 1e-6);
  s.fade = smoothstep(0.0, 1.0, min(inside.x, inside.y) / fade_width);
  if (s.fade <= 0.0) return s;
  s.valid = true;
  return s;
}

void main() {
  vec3 p = v_position;
  float footprint = length(u_eye - p) / u_viewer_focal;
  vec3 to_eye = normalize(u_eye - p);
  vec3 n = normalize(v_normal);
  if (dot(n, to_eye) < 0.0) n = -n;
  vec3 reference = u_mode == 2 ? n : to_eye;

  // Buehler: the k-th smallest penalty (angle) among valid views is the threshold.
  float threshold = 0.0;
  if (u_mode == 1) {
    float best[16];
    int count = 0;
    int k = clamp(u_k, 1, 16);
    for (int i = 0; i < u_view_count; ++i) {
      Sample s = LookUp(i, p, n, reference, footprint);
      if (!s.valid) continue;
      float penalty = 2.0 * asin(min(sqrt(0.5 * s.h), 1.0));  // the angle, stably
      int j = min(count, k - 1);
      if (count >= k && penalty >= best[k - 1]) continue;
      while (j > 0 && best[j - 1] > penalty) { best[j] = best[j - 1]; --j; }
      best[j] = penalty;
      count = min(count + 1, k);
    }
    threshold = count == 0 ? 0.0 : best[count - 1] * 1.000001 + 1e-7;
  }

  float max_log = kNegativeHuge;
  float sum = 0.0;
  vec3 accumulated = vec3(0.0);
  float nearest_h = 1e30;
  vec3 nearest_color = vec3(0.0);
  for (int i = 0; i < u_view_count; ++i) {
    Sample s = LookUp(i, p, n, reference, footprint);
    if (!s.valid) continue;
    float h = s.h;
    if (h < nearest_h) { nearest_h = h; nearest_color = s.color.rgb; }
    if (h <= kEpipole) {
      // The epipole: D (or the normal, for diffuse) coincides with this view: use it alone.
      o_color = vec4(s.color.rgb, 1.0);
      return;
    }
    float log_w;
    if (u_mode == 1) {
      float penalty = 2.0 * asin(min(sqrt(0.5 * h), 1.0));
      if (penalty >= threshold) continue;
      log_w = log(1.0 / penalty - 1.0 / threshold);
    } else {
      if (h >= 1.0) continue;  // c <= 0: back-projection
      log_w = LogImprovedWeight(h, u_alpha);
    }
    log_w += log(s.fade * s.color.a);
    if (!(log_w > kNegativeHuge)) continue;  // also rejects NaN
    if (log_w > max_log) {
      float rescale = exp(max_log - log_w);
      accumulated *= rescale;
      sum *= rescale;
      max_log = log_w;
    }
    float e = exp(log_w - max_log);
    accumulated += e * s.color.rgb;
    sum += e;
  }
  if (sum > 0.0) {
    o_color = vec4(accumulated / sum, 1.0);  // sum >= 1: the largest term contributes 1
  } else if (u_fallback == 0 && nearest_h < 1e30) {
    o_color = vec4(nearest_color, 1.0);
  } else if (u_fallback == 2) {
    o_color = vec4(0.0);
  } else {
    o_color = vec4(vec3(0.04 + 0.2 * abs(dot(n, to_eye))), 1.0);  // the bare mesh
  }
}
