// Unstructured lumigraph rendering: rasterize the proxy; the fragment shader blends.
layout(location = 0) in vec3 a_position;  // re-centred local frame
layout(location = 1) in vec3 a_normal;

uniform mat4 u_clip_from_local;

out vec3 v_position;
out vec3 v_normal;
// The depth pre-pass links this shader too: both passes must compute the same depths.
invariant gl_Position;

void main() {
  v_position = a_position;
  v_normal = a_normal;
  gl_Position = u_clip_from_local * vec4(a_position, 1.0);
}
