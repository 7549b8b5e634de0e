// Camera frusta and other overlay lines.
layout(location = 0) in vec3 a_position;
uniform mat4 u_clip_from_local;
void main() { gl_Position = u_clip_from_local * vec4(a_position, 1.0); }
