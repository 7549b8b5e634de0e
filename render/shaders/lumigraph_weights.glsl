// The improved blending weight in the log domain (see lumigraph.frag), shared by the
// renderer and the test that checks it against a long-double reference on the GPU.
//
// GLSL has neither log1p nor expm1, and GPU log/exp are only accurate to about 2^-21
// in absolute terms near 1: both switch to their Taylor series for small arguments
// (truncation error below 1e-12 relative) and use log/exp only where the result is
// large enough for that absolute error not to matter. render/blend_weights.cpp mirrors
// these on the CPU, and blend_weights_test.cpp bounds their error.
float Log1p(float x) {
  if (abs(x) < 0.05) {
    // x - x^2/2 + x^3/3 - ... to x^8: the first dropped term is x^9/9 < 3e-13 x.
    return x * (1.0 + x * (-1.0 / 2.0 + x * (1.0 / 3.0 + x * (-1.0 / 4.0 + x * (1.0 / 5.0 +
           x * (-1.0 / 6.0 + x * (1.0 / 7.0 + x * (-1.0 / 8.0))))))));
  }
  return log(1.0 + x);
}
float Expm1(float y) {
  if (abs(y) < 0.05) {
    // y + y^2/2! + ... to y^7/7!: the first dropped term is y^8/8! < 1e-15 y.
    return y * (1.0 + y * (1.0 / 2.0 + y * (1.0 / 6.0 + y * (1.0 / 24.0 + y * (1.0 / 120.0 +
           y * (1.0 / 720.0 + y * (1.0 / 5040.0)))))));
  }
  return exp(y) - 1.0;
}
// log w of the improved weight for h = 1 - c in (0, 1).
float LogImprovedWeight(float h, float alpha) {
  float a_log_c = alpha * Log1p(-h);
  return a_log_c - log(-Expm1(a_log_c));
}
