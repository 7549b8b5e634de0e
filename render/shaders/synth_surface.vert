// Synthetic capture: transforms the object (or the backdrop sphere) into clip space
// and hands the fragment shader object-frame positions and normals.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_clip_from_object;

out vec3 v_position;  // object frame
out vec3 v_normal;    // object frame
// Both programs (depth pre-pass, shading) must compute the same depth for LEQUAL to pass.
invariant gl_Position;

void main() {
  v_position = a_position;
  v_normal = a_normal;
  gl_Position = u_clip_from_object * vec4(a_position, 1.0);
}
