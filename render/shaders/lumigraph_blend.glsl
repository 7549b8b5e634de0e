// Unstructured lumigraph rendering, per pixel over the source views: the weights, the
// occlusion test and the blend, shared word for word by the native renderer (GL 4.5:
// lumigraph.frag) and the web viewer (GLSL ES 3.00: lumigraph_web.frag, `ulr export-web`),
// so the two cannot drift. Each platform file supplies what differs - where the cameras
// live (LoadView), how a depth map stores depth (StoredDepth), the tile lists
// (ListedView, ListedLogRest) - and its main(). Prepended before this file: ULR_SELECTION
// and ULR_BUEHLER (0 or 1), then lumigraph_weights.glsl.
//
// Weights (u_mode):
//  0 improved - Berrier et al., "Improved Appearance Rendering for Photogrammetrically
//    Acquired 3D Models", section IV: w = c^a / (1 - c^a), c the cosine
//    between (C_i - p) and (D - p); all views; evaluated in the log domain.
//  1 buehler  - Buehler et al. 2001: penalty = angle, thresh = the k-th smallest penalty,
//    w = 1/penalty - 1/thresh for the views below it.
//  2 diffuse  - view-independent: the improved weight with c taken against the surface
//    normal instead of the viewer: the flat texture photogrammetry exports (Berrier et al., Fig. 1).
// A view gets no weight where p falls outside its image, behind it, outside its mask,
// or where its depth map shows a closer surface (tolerance grows with depth and slope).
// 1 - c comes from the half-angle, |u - v|^2 / 2, with no cancellation; normalization
// is an online log-sum-exp, so no weight underflows or overflows for a in [1, 1e4].
//
// View selection (ULR_SELECTION): each 16x16 tile of the output has a list of
// the views that can matter there (render/lumigraph/tile_selection.h) and a bound on
// the weight of those it dropped. A pixel blends its tile's list; where its own kept
// weight K is too small against the dropped bound D for D / (D + K) to stay within the
// budget (its kept views occluded, say), or where Buehler's k nearest might include a
// dropped view, it blends every view instead. A dropped share s moves a colour by at
// most s, so every pixel is within the budget of the exact blend.
//
// Weights come before fetches: a view whose weight cannot change the sum (below
// exp(-120) of the largest so far: an exact float zero) or cannot be among Buehler's k
// nearest costs no texture fetch. Colours are stored premultiplied by the mask alpha,
// so filtering never mixes the background under alpha 0 into a silhouette.

struct View {
  mat4 cam_from_local;
  vec4 intrinsics;  // fx, fy, cx, cy in the view's pixels
  vec4 image;       // width, height in pixels; unused
  vec4 layer;       // uv = pixel * layer.xy; layer.z: angle of one depth texel (radians)
  vec4 center;      // camera centre, local frame
};
// Supplied by the platform file (declared here, defined after).
View LoadView(int i);
float StoredDepth(int i, vec2 uv);  // camera-frame z of view i's nearest surface at uv
int ListedView(int entry);          // a tile list's entry: the view
float ListedLogRest(int entry);     // ... and what it and the rest can still add (log)

uniform int u_view_count;
uniform sampler2DArray u_colors;  // sRGB layers (decoded to linear), premultiplied; alpha = mask
uniform vec3 u_eye;               // viewer position D, local frame
uniform int u_mode;
uniform float u_alpha;
uniform int u_k;
uniform bool u_occlusion;
uniform float u_depth_epsilon;    // relative depth tolerance
uniform int u_fallback;           // 0 nearest unoccluded view, 1 mesh colour, 2 transparent
uniform float u_border_fade;      // fade width, fraction of the image's short side
uniform float u_viewer_focal;     // the output camera's focal length, pixels
uniform float u_log_budget_odds;  // log((1 - budget) / budget): K / D must reach its exp
// Compiled in (ULR_SELECTION, ULR_BUEHLER: 0 or 1, defined before this file): a software
// rasterizer runs a branch it cannot rule out at compile time under a mask, loops
// included, so each variant carries only the code it runs.
const bool kSelection = ULR_SELECTION != 0;  // blend each tile's list (else every view)
const bool kBuehler = ULR_BUEHLER != 0;      // u_mode is 1

const float kNegativeHuge = -3.0e38;
// 1 - c below which two directions are the same up to float rounding of normalize()
// (an angle of 1.4e-5 rad): the view is then used alone (epipole consistency).
const float kEpipole = 1e-10;
// exp(-120) is below the smallest float (1.4e-45): such a term adds an exact zero.
const float kNegligibleLog = 120.0;

// Where a view sees p, before any texture is fetched.
struct ViewRay {
  vec3 x;          // p in the view's camera frame
  vec2 pixel;      // its position in the view's image
  vec3 to_camera;  // unit direction p -> the view's centre
  float h;         // 1 - c against the reference direction, from the half-angle
  float fade;      // towards the image border, so views enter and leave without seams
};

// False where view i cannot see p: behind it, outside its image, on its border.
bool Project(View v, vec3 p, vec3 reference, out ViewRay r) {
  r.x = (v.cam_from_local * vec4(p, 1.0)).xyz;
  if (r.x.z <= 0.0) return false;
  r.pixel = v.intrinsics.xy * (r.x.xy / r.x.z) + v.intrinsics.zw;
  vec2 size = v.image.xy;
  if (any(lessThan(r.pixel, vec2(0.0))) || any(greaterThan(r.pixel, size))) return false;
  r.to_camera = normalize(v.center.xyz - p);
  r.h = 0.5 * dot(r.to_camera - reference, r.to_camera - reference);
  vec2 inside = min(r.pixel, size - r.pixel);
  float fade_width = max(u_border_fade * min(size.x, size.y), 1e-6);
  r.fade = smoothstep(0.0, 1.0, min(inside.x, inside.y) / fade_width);
  return r.fade > 0.0;
}

// The depth test: false where view i's depth map shows a closer surface.
bool Unoccluded(int i, View v, ViewRay r, vec3 n) {
  // At the epipole the view looks along the viewer's own ray: what the viewer sees,
  // it sees. Skipping the test there keeps a source view exact at depth edges.
  if (!u_occlusion || (u_mode != 2 && r.h <= kEpipole)) return true;
  float stored = StoredDepth(i, r.pixel * v.layer.xy);
  // A depth texel spans x.z * texel_angle across; on a surface tilted by theta from
  // the ray, depth changes by that times tan(theta) per texel.
  float cos_theta = max(abs(dot(n, r.to_camera)), 0.05);
  float tan_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0)) / cos_theta;
  float tolerance = r.x.z * (u_depth_epsilon + 2.0 * v.layer.z * tan_theta);
  return !(r.x.z > stored + tolerance);
}

// View i's colour at p (un-premultiplied) and its mask alpha (0: masked out).
// `footprint`: the size of one output pixel at p, in world units across the ray.
vec4 Fetch(int i, View v, ViewRay r, float footprint) {
  // Mip level from the footprint in this view's texels. Not from screen derivatives:
  // they are undefined in this non-uniform loop and explode at depth edges, where a
  // 2x2 quad straddles two surfaces.
  float texels = footprint / (r.x.z * v.layer.z);
  vec4 c = textureLod(u_colors, vec3(r.pixel * v.layer.xy, float(i)), log2(max(texels, 1.0)));
  return c.a > 0.0 ? vec4(c.rgb / c.a, c.a) : vec4(0.0);
}

float Penalty(float h) { return 2.0 * asin(min(sqrt(0.5 * h), 1.0)); }  // the angle, stably

// The views a loop visits: a tile's list, or every view.
int ViewIndex(bool listed, int first, int j) { return listed ? ListedView(first + j) : j; }

// Buehler: the k-th smallest penalty (angle) among the valid views is the threshold;
// `found`: how many valid views it was taken over (at most k).
float BuehlerThreshold(bool listed, int first, int count, vec3 p, vec3 n, vec3 reference, float footprint,
                       out int found) {
  float best[16];
  found = 0;
  int k = clamp(u_k, 1, 16);
  for (int j = 0; j < count; ++j) {
    int i = ViewIndex(listed, first, j);
    View v = LoadView(i);  // loaded once: SSBO reads are gathers on a software rasterizer
    ViewRay r;
    if (!Project(v, p, reference, r)) continue;
    float penalty = Penalty(r.h);
    if (found >= k && penalty >= best[k - 1]) continue;  // cannot enter: no fetch
    if (!Unoccluded(i, v, r, n) || Fetch(i, v, r, footprint).a <= 0.0) continue;
    int slot = min(found, k - 1);
    while (slot > 0 && best[slot - 1] > penalty) { best[slot] = best[slot - 1]; --slot; }
    best[slot] = penalty;
    found = min(found + 1, k);
  }
  return found == 0 ? 0.0 : best[found - 1] * 1.000001 + 1e-7;
}

struct Blend {
  vec3 color;      // the normalized blend (or the epipole view's colour)
  float log_sum;   // log of the blend's total weight; kNegativeHuge: no weight
  bool epipole;    // a view at the epipole, used alone
  float log_rest;  // a list stopped early: what its rest could have added; else kNegativeHuge
};

Blend BlendViews(bool listed, int first, int count, vec3 p, vec3 n, vec3 reference, float footprint,
                 float threshold) {
  float max_log = kNegativeHuge;
  float sum = 0.0;
  vec3 accumulated = vec3(0.0);
  bool stop_early = listed && !kBuehler && u_log_budget_odds < 1e30;
  // With a budget a list holds the views that face p, heaviest first: weight first, so
  // that a negligible one costs no fetch. Otherwise (every view, or the exact list of all
  // that might weigh anything) most that project here are occluded, seeing the far
  // side: the depth test first, before the weight's logarithms.
  bool weight_first = stop_early;
  for (int j = 0; j < count; ++j) {
    // The list is heaviest first: stop once what the rest can add fits the budget.
    if (stop_early && sum > 0.0 && max_log + log(sum) - ListedLogRest(first + j) >= u_log_budget_odds) {
      return Blend(accumulated / sum, max_log + log(sum), false, ListedLogRest(first + j));
    }
    int i = ViewIndex(listed, first, j);
    View v = LoadView(i);  // loaded once: SSBO reads are gathers on a software rasterizer
    ViewRay r;
    if (!Project(v, p, reference, r)) continue;
    if (!weight_first && !Unoccluded(i, v, r, n)) continue;
    bool epipole = r.h <= kEpipole;
    float log_w = 0.0;
    if (!epipole) {
      if (kBuehler) {
        float penalty = Penalty(r.h);
        if (penalty >= threshold) continue;
        log_w = log(1.0 / penalty - 1.0 / threshold);
      } else {
        if (r.h >= 1.0) continue;  // c <= 0: back-projection
        log_w = LogImprovedWeight(r.h, u_alpha);
      }
      // The mask alpha only lowers the weight further: no fetch for a term that adds zero.
      if (log_w + log(r.fade) < max_log - kNegligibleLog) continue;
    }
    if (weight_first && !Unoccluded(i, v, r, n)) continue;
    vec4 c = Fetch(i, v, r, footprint);
    if (c.a <= 0.0) continue;
    if (epipole) {
      // The epipole: D (or the normal, for diffuse) coincides with this view: use it alone.
      return Blend(c.rgb, 0.0, true, kNegativeHuge);
    }
    log_w += log(r.fade * c.a);
    if (!(log_w > kNegativeHuge)) continue;  // also rejects NaN
    if (log_w > max_log) {
      float rescale = exp(max_log - log_w);
      accumulated *= rescale;
      sum *= rescale;
      max_log = log_w;
    }
    float e = exp(log_w - max_log);
    accumulated += e * c.rgb;
    sum += e;
  }
  if (!(sum > 0.0)) return Blend(vec3(0.0), kNegativeHuge, false, kNegativeHuge);
  return Blend(accumulated / sum, max_log + log(sum), false, kNegativeHuge);  // sum >= 1: the largest term contributes 1
}

// The fallback where no view has weight: the nearest valid view (false: none sees p).
bool NearestView(vec3 p, vec3 n, vec3 reference, float footprint, out vec3 color) {
  float nearest_h = 1e30;
  for (int i = 0; i < u_view_count; ++i) {
    View v = LoadView(i);
    ViewRay r;
    if (!Project(v, p, reference, r) || !(r.h < nearest_h) || !Unoccluded(i, v, r, n)) continue;
    vec4 c = Fetch(i, v, r, footprint);
    if (c.a <= 0.0) continue;
    nearest_h = r.h;
    color = c.rgb;
  }
  return nearest_h < 1e30;
}

// The surface point a pixel shows, with what every loop needs of it.
struct Surface {
  vec3 p;          // local frame
  vec3 n;          // unit normal, turned towards the viewer
  vec3 to_eye;     // unit direction p -> D
  vec3 reference;  // what the weights measure angles against: to_eye, or n for diffuse
  float footprint; // one output pixel at p, world units across the ray
};

Surface SurfaceAt(vec3 p, vec3 normal) {
  Surface s;
  s.p = p;
  s.footprint = length(u_eye - p) / u_viewer_focal;
  s.to_eye = normalize(u_eye - p);
  s.n = normalize(normal);
  if (dot(s.n, s.to_eye) < 0.0) s.n = -s.n;
  s.reference = u_mode == 2 ? s.n : s.to_eye;
  return s;
}

// The exact blend over every view, and the fallback where none has weight: linear
// colour, alpha 1 (0 for the transparent fallback).
vec4 ShadeEveryView(Surface s) {
  int found = 0;
  float threshold = 0.0;
  if (kBuehler) threshold = BuehlerThreshold(false, 0, u_view_count, s.p, s.n, s.reference, s.footprint, found);
  Blend b = BlendViews(false, 0, u_view_count, s.p, s.n, s.reference, s.footprint, threshold);
  vec3 nearest;
  if (b.epipole || b.log_sum > kNegativeHuge) return vec4(b.color, 1.0);
  if (u_fallback == 0 && NearestView(s.p, s.n, s.reference, s.footprint, nearest)) return vec4(nearest, 1.0);
  if (u_fallback == 2) return vec4(0.0);
  return vec4(vec3(0.04 + 0.2 * abs(dot(s.n, s.to_eye))), 1.0);  // the bare mesh
}
