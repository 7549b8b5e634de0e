in float v_depth;
out float o_depth;  // camera-frame z of the nearest surface; cleared to "nothing" (huge)

void main() { o_depth = v_depth; }
