// Depth pre-pass of the proxy (lumigraph.vert): no colour, only the nearest depth, so
// the blend that follows (depth test LEQUAL, no depth writes) shades each visible pixel
// once instead of once per surface layer drawn before the nearest one.
void main() {}
