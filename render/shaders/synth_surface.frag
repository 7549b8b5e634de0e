// Synthetic capture: the object's appearance, in linear radiance.
//
// Materials (u_material): 0 patinated metal — polished bronze showing through a
// mottled matte patina, so highlights move with the viewer; 1 matte stone —
// Lambertian, for contrast; 2 fiducials — unlit white dots on black, for tests that
// locate known 3-D points in the photos; 3 relief gold — the collar's bands (by
// distance from its axis, object units): polished smooth gold, which SIFT finds almost
// nothing on, between bands of a fine engraved relief that it finds plenty on. u_surface 1
// draws the cluttered backdrop.
// Textures are procedural in the object frame, seeded, so SIFT finds stable blobs
// and corners at several scales.
in vec3 v_position;
in vec3 v_normal;

uniform int u_surface;           // 0 object, 1 backdrop, 2 support (matte, outside the mask)
uniform int u_material;
uniform uint u_seed;
uniform float u_texture_scale;   // texture features per object radius
uniform float u_roughness;       // GGX roughness of the polished metal
uniform vec3 u_metal_f0;         // reflectance of the bare metal at normal incidence
uniform vec3 u_eye;              // camera centre, object frame
uniform int u_light_count;
uniform vec3 u_light_position[8];   // object frame
uniform vec3 u_light_intensity[8];  // linear RGB radiant intensity
uniform vec3 u_ambient;             // uniform ambient radiance
uniform mat3 u_room_from_object;   // orientation of the backdrop and the environment
uniform int u_fiducial_count;
uniform vec3 u_fiducial[16];
uniform float u_fiducial_radius;

out vec4 o_color;  // rgb: linear radiance; a: 1 on the object, 0 elsewhere

const float kPi = 3.14159265358979;

// pcg3d (Jarcho & Olano, "Hash Functions for GPU Rendering", JCGT 2020): integer-only,
// so the pattern is the same on every driver.
uvec3 Pcg3d(uvec3 v) {
  v = v * 1664525u + 1013904223u;
  v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
  v ^= v >> 16u;
  v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
  return v;
}
vec3 Random3(ivec3 cell, uint salt) {
  return vec3(Pcg3d(uvec3(cell) ^ uvec3(u_seed, salt, u_seed * 7u + salt))) * (1.0 / 4294967296.0);
}

float ValueNoise(vec3 p, uint salt) {
  ivec3 i = ivec3(floor(p));
  vec3 f = fract(p);
  vec3 s = f * f * (3.0 - 2.0 * f);
  float n000 = Random3(i, salt).x, n100 = Random3(i + ivec3(1, 0, 0), salt).x;
  float n010 = Random3(i + ivec3(0, 1, 0), salt).x, n110 = Random3(i + ivec3(1, 1, 0), salt).x;
  float n001 = Random3(i + ivec3(0, 0, 1), salt).x, n101 = Random3(i + ivec3(1, 0, 1), salt).x;
  float n011 = Random3(i + ivec3(0, 1, 1), salt).x, n111 = Random3(i + ivec3(1, 1, 1), salt).x;
  return mix(mix(mix(n000, n100, s.x), mix(n010, n110, s.x), s.y),
             mix(mix(n001, n101, s.x), mix(n011, n111, s.x), s.y), s.z);
}

float Fbm(vec3 p, uint salt) {
  float sum = 0.0, amplitude = 0.5;
  for (int octave = 0; octave < 4; ++octave) {
    sum += amplitude * ValueNoise(p, salt + uint(octave));
    p = p * 2.03 + vec3(17.1, 3.7, 9.2);
    amplitude *= 0.5;
  }
  return sum / 0.9375;
}

// Random dots (one candidate per cell, 3x3x3 neighbourhood): returns coverage in
// [0, 1] with an anti-aliased edge, and the dot's random colour code in `code`.
float Dots(vec3 p, uint salt, out vec3 code) {
  ivec3 base = ivec3(floor(p));
  float coverage = 0.0;
  code = vec3(0.0);
  float edge = max(fwidth(p.x) + fwidth(p.y) + fwidth(p.z), 1e-4);
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) {
        ivec3 cell = base + ivec3(x, y, z);
        vec3 r = Random3(cell, salt);
        vec3 centre = vec3(cell) + r;
        float radius = 0.18 + 0.22 * Random3(cell, salt + 101u).x;
        float d = length(p - centre) - radius;
        float c = 1.0 - smoothstep(-edge, edge, d);
        if (c > coverage) {
          coverage = c;
          code = Random3(cell, salt + 202u);
        }
      }
  return coverage;
}

struct Surface {
  vec3 albedo;     // diffuse reflectance
  float metal;     // 0 patina/stone, 1 bare metal
};

Surface PatinatedMetal(vec3 p) {
  vec3 q = p * u_texture_scale;
  float patina = Fbm(q * 0.9, 1u);
  vec3 code;
  float dots = Dots(q * 2.1, 11u, code);
  vec3 code_small;
  float small_dots = Dots(q * 5.3, 23u, code_small);
  Surface s;
  // Verdigris and dark-brown patina, mottled.
  vec3 green = vec3(0.10, 0.32, 0.24), brown = vec3(0.16, 0.08, 0.035);
  s.albedo = mix(brown, green, smoothstep(0.35, 0.65, Fbm(q * 2.7, 5u)));
  s.albedo = mix(s.albedo, vec3(0.55, 0.50, 0.38) * (0.5 + code.x), dots * 0.85);
  s.albedo = mix(s.albedo, vec3(0.03), small_dots * step(0.5, code_small.y));
  // Bare metal where the patina has worn away: a sharp, textured boundary.
  s.metal = smoothstep(0.46, 0.54, patina) * (1.0 - dots);
  return s;
}

// The collar's bands: engraved relief at 0.40-0.52, 0.70-0.80 and beyond 0.94 from the
// axis, polished between (its neck is at 0.4, its hem at 1.0).
float ReliefBand(vec3 p) {
  float r = length(p.xy);
  float edge = max(fwidth(r), 1e-4);
  float band = 1.0 - smoothstep(0.52 - edge, 0.52 + edge, r);
  band += smoothstep(0.70 - edge, 0.70 + edge, r) * (1.0 - smoothstep(0.80 - edge, 0.80 + edge, r));
  band += smoothstep(0.94 - edge, 0.94 + edge, r);
  return clamp(band, 0.0, 1.0);
}

// Relief bands: the patinated metal's engraved pattern in gold and dark niello (its
// features are what SIFT matches on the jug); polished bands: bare gold, which mirrors
// the room and has no pattern of its own.
Surface ReliefGold(vec3 p) {
  Surface s = PatinatedMetal(p);
  float tone = dot(s.albedo, vec3(0.9, 0.9, 1.2));
  s.albedo = tone * vec3(1.5, 1.05, 0.42);
  s.metal = mix(1.0, s.metal, ReliefBand(p));
  return s;
}

Surface MatteStone(vec3 p) {
  vec3 q = p * u_texture_scale;
  vec3 code;
  float dots = Dots(q * 2.4, 31u, code);
  vec3 code_small;
  float small_dots = Dots(q * 6.1, 37u, code_small);
  Surface s;
  float grain = Fbm(q * 3.0, 41u);
  s.albedo = mix(vec3(0.42, 0.38, 0.33), vec3(0.70, 0.66, 0.58), grain);
  s.albedo = mix(s.albedo, vec3(0.12, 0.10, 0.09) + 0.5 * code, dots * 0.9);
  s.albedo = mix(s.albedo, vec3(0.05), small_dots * step(0.4, code_small.x));
  s.metal = 0.0;
  return s;
}

// Trowbridge-Reitz / GGX distribution (Walter et al. 2007), alpha = roughness^2.
float D_Ggx(float n_dot_h, float alpha) {
  float a2 = alpha * alpha;
  float d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
  return a2 / (kPi * d * d);
}
// Height-correlated Smith visibility, V = G / (4 n.l n.v) (Heitz 2014).
float V_SmithGgxCorrelated(float n_dot_v, float n_dot_l, float alpha) {
  float a2 = alpha * alpha;
  float gv = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
  float gl = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
  return 0.5 / max(gv + gl, 1e-7);
}
// Schlick 1994 Fresnel.
vec3 F_Schlick(vec3 f0, float v_dot_h) {
  return f0 + (1.0 - f0) * pow(1.0 - v_dot_h, 5.0);
}

// What polished metal mirrors: a dim room with a bright ceiling and one softbox, so
// bare metal shows view-dependent reflections and not only point-light highlights.
vec3 Environment(vec3 direction_in_object) {
  vec3 d = normalize(u_room_from_object * direction_in_object);
  float ceiling = smoothstep(-0.3, 0.9, d.z);
  vec3 softbox_direction = normalize(vec3(0.6, -0.5, 0.62));
  float softbox = exp(-dot(d - softbox_direction, d - softbox_direction) / 0.04);
  return vec3(0.03) + vec3(0.22, 0.21, 0.2) * ceiling + vec3(1.6) * softbox;
}

vec3 Backdrop(vec3 p) {
  vec3 d = normalize(u_room_from_object * p) * 6.0;
  vec3 code;
  float blobs = Dots(d * 1.3, 51u, code);
  vec3 base = mix(vec3(0.25, 0.22, 0.20), vec3(0.45, 0.42, 0.36), Fbm(d * 2.0, 53u));
  vec3 stripes = vec3(step(0.5, fract(d.z * 1.7 + Fbm(d, 57u))));
  base = mix(base, base * 0.5, stripes * 0.6);
  return mix(base, 0.15 + 0.7 * code, blobs);
}

void main() {
  if (u_surface == 1) {
    o_color = vec4(Backdrop(v_position), 0.0);
    return;
  }
  if (u_material == 2 && u_surface == 0) {
    float inside = 0.0;
    float edge = max(fwidth(v_position.x) + fwidth(v_position.y) + fwidth(v_position.z), 1e-6);
    for (int i = 0; i < u_fiducial_count; ++i) {
      float d = length(v_position - u_fiducial[i]) - u_fiducial_radius;
      inside = max(inside, 1.0 - smoothstep(-edge, edge, d));
    }
    o_color = vec4(vec3(inside), 1.0);
    return;
  }

  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_position);
  if (dot(n, v) < 0.0) n = -n;  // two-sided: insides of concavities seen from above
  bool support = u_surface == 2;
  int material = support ? 1 : u_material;  // the stand is matte stone, whatever the object
  Surface s = material == 0 ? PatinatedMetal(v_position) : material == 3 ? ReliefGold(v_position) : MatteStone(v_position);
  bool metallic = material == 0 || material == 3;
  float alpha = max(u_roughness * u_roughness, 1e-3);
  float n_dot_v = max(dot(n, v), 1e-4);

  vec3 radiance = u_ambient * s.albedo * (1.0 - s.metal);
  if (metallic) {
    radiance += s.metal * F_Schlick(u_metal_f0, n_dot_v) * Environment(reflect(-v, n));
  }
  for (int i = 0; i < u_light_count; ++i) {
    vec3 to_light = u_light_position[i] - v_position;
    float distance2 = dot(to_light, to_light);
    vec3 l = to_light * inversesqrt(distance2);
    float n_dot_l = dot(n, l);
    if (n_dot_l <= 0.0) continue;
    vec3 irradiance = u_light_intensity[i] * (n_dot_l / distance2);
    vec3 h = normalize(l + v);
    vec3 diffuse = s.albedo * (1.0 - s.metal) / kPi;
    vec3 specular = vec3(0.0);
    if (metallic) {
      vec3 f0 = mix(vec3(0.04), u_metal_f0, s.metal);
      float a = mix(0.6, alpha, s.metal);  // patina: a rough dielectric sheen
      specular = D_Ggx(max(dot(n, h), 0.0), a) * V_SmithGgxCorrelated(n_dot_v, n_dot_l, a) *
                 F_Schlick(f0, max(dot(v, h), 0.0));
    }
    radiance += irradiance * (diffuse + specular);
  }
  o_color = vec4(radiance, support ? 0.0 : 1.0);
}
