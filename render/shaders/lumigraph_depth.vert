// Per-view depth maps (Berrier et al., "Occlusion Detection"; Wood et al.'s shadow-map
// test): the proxy mesh seen from one source camera, storing camera-frame depth z.
layout(location = 0) in vec3 a_position;

uniform mat4 u_clip_from_local;
uniform mat4 u_cam_from_local;

out float v_depth;

void main() {
  v_depth = (u_cam_from_local * vec4(a_position, 1.0)).z;
  gl_Position = u_clip_from_local * vec4(a_position, 1.0);
}
