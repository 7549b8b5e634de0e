// Writes a view's mask into its layer's alpha (the colour is masked off): the JPEG's
// colour bytes stay as they were shipped.
uniform sampler2D u_mask;
out vec4 o_color;

void main() { o_color = vec4(0.0, 0.0, 0.0, texelFetch(u_mask, ivec2(gl_FragCoord.xy), 0).r); }
