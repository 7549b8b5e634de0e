// Test only: evaluates LogImprovedWeight over a grid, h along x (log-spaced in
// [1e-7, 1)), alpha along y (log-spaced in [1, 1e4]).
uniform vec2 u_size;
out vec4 o_value;  // r: log w; g: h; b: alpha

void main() {
  vec2 t = (gl_FragCoord.xy - 0.5) / max(u_size - 1.0, vec2(1.0));
  float h = pow(10.0, -7.0 + 6.99 * t.x);
  float alpha = pow(10.0, 4.0 * t.y);
  o_value = vec4(LogImprovedWeight(h, alpha), h, alpha, 1.0);
}
