// The lumigraph blend on GL 4.5 (the native renderer): the shared weights and blend
// (lumigraph_blend.glsl, prepended) with the cameras and tile lists in storage buffers,
// view selection per tile, and one full-screen pass over the pre-pass's geometry buffer.
//
// View selection (ULR_SELECTION): each 16x16 tile of the output has a list of
// the views that can matter there (render/lumigraph/tile_selection.h) and a bound on
// the weight of those it dropped. A pixel blends its tile's list; where its own kept
// weight K is too small against the dropped bound D for D / (D + K) to stay within the
// budget (its kept views occluded, say), or where Buehler's k nearest might include a
// dropped view, it blends every view instead. A dropped share s moves a colour by at
// most s, so every pixel is within the budget of the exact blend.

// A full-screen pass over the pre-pass's geometry buffer: each covered pixel once.
uniform sampler2D u_positions;  // the nearest surface point, local frame; w = 1 where covered
uniform sampler2D u_normals;
uniform sampler2DArray u_depths;  // camera-frame depth per view

layout(std430, binding = 0) readonly buffer Views { View views[]; };

struct TileList {
  uint first;               // into tile_views
  uint count;
  float log_dropped;        // log of the dropped views' largest weight sum; -3e38: none
  float min_dropped_angle;  // Buehler: the smallest angle a dropped view can have
};
layout(std430, binding = 1) readonly buffer Tiles { TileList tiles[]; };
struct TileEntry {
  uint view;
  float log_rest;  // log of the largest weight this entry and the rest can add (dropped included)
};
layout(std430, binding = 2) readonly buffer TileViews { TileEntry tile_views[]; };
// How many pixels fell back from their tile's list to every view (rare, so an atomic
// add costs little there; one for every pixel would cost a tenth of the frame on a
// software rasterizer).
layout(std430, binding = 3) buffer SelectionCounts { uint fallback_pixels; };

uniform int u_tile_size;          // output pixels per tile side
uniform int u_tiles_x;            // tiles per row

out vec4 o_color;  // linear colour; alpha 1 where the proxy is drawn (0: transparent fallback)

View LoadView(int i) { return views[i]; }
float StoredDepth(int i, vec2 uv) { return textureLod(u_depths, vec3(uv, float(i)), 0.0).r; }
int ListedView(int entry) { return int(tile_views[entry].view); }
float ListedLogRest(int entry) { return tile_views[entry].log_rest; }

// Whether a tile's blend is exact enough: within the budget, or Buehler's k nearest.
bool WithinBudget(Blend b, TileList tile, int found, float threshold) {
  if (b.epipole) return true;
  if (!(b.log_sum > kNegativeHuge)) return false;  // no weight: the full loop decides the fallback
  if (kBuehler) return found >= clamp(u_k, 1, 16) && threshold <= tile.min_dropped_angle;
  float rest = max(tile.log_dropped, b.log_rest);  // a list stopped early: its rest bounds the dropped
  return rest <= kNegativeHuge || b.log_sum - rest >= u_log_budget_odds;
}

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  vec4 surface = texelFetch(u_positions, pixel, 0);
  if (surface.w == 0.0) discard;  // no proxy here: the target keeps its clear colour
  Surface s = SurfaceAt(surface.xyz, texelFetch(u_normals, pixel, 0).xyz);
  if (kSelection) {
    ivec2 t = pixel / u_tile_size;
    TileList tile = tiles[t.y * u_tiles_x + t.x];
    int first = int(tile.first), count = int(tile.count);
    int found = 0;
    float threshold = 0.0;
    if (kBuehler) threshold = BuehlerThreshold(true, first, count, s.p, s.n, s.reference, s.footprint, found);
    Blend b = BlendViews(true, first, count, s.p, s.n, s.reference, s.footprint, threshold);
    if (WithinBudget(b, tile, found, threshold)) {
      o_color = vec4(b.color, 1.0);
      return;
    }
    atomicAdd(fallback_pixels, 1u);
  }
  o_color = ShadeEveryView(s);
}
