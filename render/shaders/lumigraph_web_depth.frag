// A depth map in the browser: camera-frame z (lumigraph_depth.vert) as the fragment's
// depth, scaled into [0, 1], so the nearest surface wins the depth test and the
// DEPTH_COMPONENT32F layer holds z / far in full float precision.
in float v_depth;
uniform float u_inverse_far;

void main() { gl_FragDepth = clamp(v_depth * u_inverse_far, 0.0, 1.0); }
