// The GLSL ES 3.00 preamble of the web viewer's shaders (after `#version 300 es`): the
// precision WebGL2 needs stated, where GL 4.5 has it implied. Everything the native
// renderer and the browser share follows this unchanged.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp sampler2DArray;
