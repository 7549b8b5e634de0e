// Depth pre-pass of a synthetic shot (synth_surface.vert): no colour, only the nearest
// depth, so that synth_surface.frag (depth test LEQUAL, no depth writes) shades each
// visible pixel once.
void main() {}
