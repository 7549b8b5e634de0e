// The viewer's status line: white glyph coverage over a translucent dark band.
uniform sampler2D u_glyphs;  // R8 coverage, top row first
uniform ivec2 u_origin;      // the band's viewport origin, window pixels (GL: from the bottom)
out vec4 o_color;

void main() {
  ivec2 size = textureSize(u_glyphs, 0);
  ivec2 texel = ivec2(gl_FragCoord.xy) - u_origin;
  texel.y = size.y - 1 - texel.y;
  float coverage = texelFetch(u_glyphs, clamp(texel, ivec2(0), size - 1), 0).r;
  o_color = vec4(vec3(coverage), mix(0.55, 1.0, coverage));
}
