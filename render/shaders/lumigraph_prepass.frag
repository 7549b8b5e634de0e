// Depth pre-pass of the proxy (lumigraph.vert) into the geometry buffer: the nearest
// surface's position and normal per pixel, which the blend (a full-screen pass) reads,
// so that each covered pixel is shaded once.
in vec3 v_position;
in vec3 v_normal;
layout(location = 0) out vec4 o_position;  // w = 1: the proxy covers this pixel
layout(location = 1) out vec4 o_normal;

void main() {
  o_position = vec4(v_position, 1.0);
  o_normal = vec4(v_normal, 0.0);
}
