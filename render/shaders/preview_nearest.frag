// Preview: projective texturing from one source view (Debevec et al. 1996, view-
// dependent texture mapping with a single view). Where the view does not see the
// point (behind it or outside its image), flat grey shading shows the mesh instead.
// No occlusion test: this is a check of cameras against mesh, not the lumigraph.
in vec3 v_position;
in vec3 v_normal;

uniform sampler2D u_photo;         // sRGB texture: sampling returns linear colour
uniform mat4 u_view_from_local;    // the source view's camera pose
uniform vec4 u_view_intrinsics;    // fx, fy, cx, cy in pixels
uniform vec2 u_view_size;          // width, height in pixels
uniform vec3 u_eye;                // viewer position, local frame

out vec4 o_color;  // linear radiance, alpha 1 on the mesh

void main() {
  vec3 x = (u_view_from_local * vec4(v_position, 1.0)).xyz;
  vec2 pixel = u_view_intrinsics.xy * x.xy / x.z + u_view_intrinsics.zw;
  vec2 uv = pixel / u_view_size;
  bool seen = x.z > 0.0 && all(greaterThanEqual(uv, vec2(0.0))) && all(lessThanEqual(uv, vec2(1.0)));
  if (seen) {
    o_color = vec4(texture(u_photo, uv).rgb, 1.0);
  } else {
    vec3 n = normalize(v_normal);
    float headlight = abs(dot(n, normalize(u_eye - v_position)));
    o_color = vec4(vec3(0.05 + 0.25 * headlight), 1.0);
  }
}
