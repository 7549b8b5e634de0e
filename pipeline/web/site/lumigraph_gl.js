// The unstructured lumigraph on WebGL2: the views in a texture array, their cameras in a
// data texture (WebGL2 has no storage buffers), depth maps rendered here at load from
// the proxy, and the blend compiled from the very GLSL files the native renderer uses
// (shaders/lumigraph_weights.glsl and lumigraph_blend.glsl), behind a small GLSL ES 3.00
// preamble and platform file. No state leaks out: one object owns every GL resource.

const kTableTexels = 8;  // vec4s per camera row (ViewTableRow in render/lumigraph/view_layers.h)

function compile(gl, type, source, name) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
    const log = gl.getShaderInfoLog(shader);
    gl.deleteShader(shader);
    throw new Error(`${name}: ${log}`);
  }
  return shader;
}

export function linkProgram(gl, vertexSource, fragmentSource, name) {
  const program = gl.createProgram();
  const vs = compile(gl, gl.VERTEX_SHADER, vertexSource, `${name} (vertex)`);
  const fs = compile(gl, gl.FRAGMENT_SHADER, fragmentSource, `${name} (fragment)`);
  gl.attachShader(program, vs);
  gl.attachShader(program, fs);
  gl.linkProgram(program);
  gl.deleteShader(vs);
  gl.deleteShader(fs);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`${name}: ${gl.getProgramInfoLog(program)}`);
  const uniforms = {};
  const count = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS);
  for (let i = 0; i < count; ++i) {
    const info = gl.getActiveUniform(program, i);
    uniforms[info.name] = gl.getUniformLocation(program, info.name);
  }
  return { program, uniforms };
}

// clip_from_cam for x right, y down, z forward (render/gl/projection.cpp), with y not
// mirrored: the canvas shows framebuffer row 0 at the bottom, as a browser does.
function clipFromCamera(camera, near, far) {
  const m = new Float32Array(16);  // column-major
  m[0] = 2 * camera.fx / camera.width;
  m[8] = 2 * camera.cx / camera.width - 1;
  m[5] = -2 * camera.fy / camera.height;
  m[9] = 1 - 2 * camera.cy / camera.height;
  m[10] = (far + near) / (far - near);
  m[14] = -2 * far * near / (far - near);
  m[11] = 1;
  return m;
}

function multiply(a, b) {  // column-major 4x4, in double (JavaScript numbers)
  const out = new Float64Array(16);
  for (let c = 0; c < 4; ++c) {
    for (let r = 0; r < 4; ++r) {
      let s = 0;
      for (let k = 0; k < 4; ++k) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
  }
  return out;
}

// A pose {rotation: 3x3 row-major cam_from_gpu, translation} as a column-major 4x4.
export function poseMatrix(pose) {
  const R = pose.rotation, t = pose.translation;
  return [R[0], R[3], R[6], 0, R[1], R[4], R[7], 0, R[2], R[5], R[8], 0, t[0], t[1], t[2], 1];
}

export function cameraCenter(pose) {  // -R^T t
  const R = pose.rotation, t = pose.translation;
  return [-(R[0] * t[0] + R[3] * t[1] + R[6] * t[2]), -(R[1] * t[0] + R[4] * t[1] + R[7] * t[2]),
          -(R[2] * t[0] + R[5] * t[1] + R[8] * t[2])];
}

// ClipAroundSphere (render/gl/projection.h): near and far `margin` radii either side of
// the centre's depth, the near plane never at or behind the camera.
function clipAroundSphere(camera, pose, radius, margin) {
  const c = cameraCenter(pose);
  const distance = Math.hypot(c[0], c[1], c[2]);
  const near = Math.max(1e-4 * radius, distance - margin * radius);
  const far = distance + margin * radius;
  return new Float32Array(multiply(clipFromCamera(camera, near, far), poseMatrix(pose)));
}

export class LumigraphGl {
  // `scene`: lumigraph.json; `shaders`: file name -> text.
  constructor(gl, scene, shaders) {
    this.gl = gl;
    this.scene = scene;
    this.shaders = shaders;
    this.programs = {};
    const layers = scene.views.length;
    const needed = [
      [gl.MAX_ARRAY_TEXTURE_LAYERS, layers, 'texture-array layers'],
      [gl.MAX_TEXTURE_SIZE, Math.max(scene.layer.width, scene.layer.height), 'pixels of texture size'],
      [gl.MAX_TEXTURE_SIZE, layers, 'rows of a data texture'],
    ];
    for (const [what, count, name] of needed) {
      const limit = gl.getParameter(what);
      if (limit < count) throw new Error(`this device's WebGL2 allows ${limit} ${name}; this lumigraph needs ${count}`);
    }
    this.colors = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.colors);
    const levels = Math.floor(Math.log2(Math.max(scene.layer.width, scene.layer.height))) + 1;
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, levels, gl.SRGB8_ALPHA8, scene.layer.width, scene.layer.height, layers);
    this.maskTexture = gl.createTexture();
    this.framebuffer = gl.createFramebuffer();
    this.emptyVertexArray = gl.createVertexArray();
    this.uploadTable();
  }

  // The cameras' rows, 8 RGBA32F texels each (texelFetch: no filtering, no extension).
  uploadTable() {
    const gl = this.gl;
    const rows = this.scene.views;
    const data = new Float32Array(rows.length * kTableTexels * 4);
    rows.forEach((v, i) => data.set(v.table, i * kTableTexels * 4));
    this.table = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, this.table);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, kTableTexels, rows.length);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, kTableTexels, rows.length, gl.RGBA, gl.FLOAT, data);
    for (const p of [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER]) gl.texParameteri(gl.TEXTURE_2D, p, gl.NEAREST);
  }

  program(name, vertexFile, fragmentFile, defines = '') {
    if (!this.programs[name]) {
      const s = this.shaders;
      const preamble = '#version 300 es\n' + s['lumigraph_es300.glsl'] + defines;
      const fragment = fragmentFile === 'lumigraph_web.frag'
        ? preamble + s['lumigraph_weights.glsl'] + '\n' + s['lumigraph_blend.glsl'] + '\n' + s['srgb_encode.glsl'] + '\n' +
          s[fragmentFile]
        : preamble + s[fragmentFile];
      this.programs[name] = linkProgram(this.gl, preamble + s[vertexFile], fragment, `${vertexFile} + ${fragmentFile}`);
    }
    return this.programs[name];
  }

  // The proxy from the glb: positions (re-centred) and normals, uint32 triangles.
  setMesh(mesh) {
    const gl = this.gl;
    this.vertexArray = gl.createVertexArray();
    gl.bindVertexArray(this.vertexArray);
    const attribute = (location, data) => {
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
    };
    attribute(0, mesh.positions);
    attribute(1, mesh.normals);
    const indices = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, indices);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, mesh.indices, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    this.indexCount = mesh.indices.length;
  }

  // View i's layer: the JPEG's bytes as they are (sRGB, premultiplied at export), then
  // the mask into alpha alone, so no colour byte is decoded and encoded again.
  setView(i, photo, mask) {
    const gl = this.gl;
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.colors);
    gl.texSubImage3D(gl.TEXTURE_2D_ARRAY, 0, 0, 0, i, photo.width, photo.height, 1, gl.RGBA, gl.UNSIGNED_BYTE, photo);
    if (!mask) return;
    gl.bindTexture(gl.TEXTURE_2D, this.maskTexture);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.R8, mask.width, mask.height, 0, gl.RED, gl.UNSIGNED_BYTE, mask);
    for (const p of [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER]) gl.texParameteri(gl.TEXTURE_2D, p, gl.NEAREST);
    const { program, uniforms } = this.program('mask', 'fullscreen.vert', 'lumigraph_web_mask.frag');
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
    gl.framebufferTextureLayer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, this.colors, 0, i);
    gl.viewport(0, 0, mask.width, mask.height);
    gl.disable(gl.DEPTH_TEST);
    gl.disable(gl.BLEND);
    gl.colorMask(false, false, false, true);
    gl.useProgram(program);
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D, this.maskTexture);
    gl.uniform1i(uniforms.u_mask, 0);
    gl.bindVertexArray(this.emptyVertexArray);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.colorMask(true, true, true, true);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  // After every view: mipmaps, then the depth maps (Berrier et al., occlusion detection),
  // drawn with the export's clip matrices into DEPTH_COMPONENT32F layers: camera-frame z
  // over u_depth_far, which WebGL2 renders without an extension.
  finishLoading() {
    const gl = this.gl, scene = this.scene;
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.colors);
    gl.generateMipmap(gl.TEXTURE_2D_ARRAY);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);

    this.depths = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.depths);
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, 1, gl.DEPTH_COMPONENT32F, scene.layer.width, scene.layer.height,
                    scene.views.length);
    for (const p of [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER]) gl.texParameteri(gl.TEXTURE_2D_ARRAY, p, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    const { program, uniforms } = this.program('depth', 'lumigraph_depth.vert', 'lumigraph_web_depth.frag');
    gl.useProgram(program);
    gl.uniform1f(uniforms.u_inverse_far, 1 / scene.depth_far);
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
    gl.framebufferTextureLayer(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, null, 0, 0);
    gl.drawBuffers([gl.NONE]);
    gl.readBuffer(gl.NONE);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.disable(gl.CULL_FACE);
    gl.viewport(0, 0, scene.layer.width, scene.layer.height);
    gl.bindVertexArray(this.vertexArray);
    scene.views.forEach((v, i) => {
      gl.framebufferTextureLayer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, this.depths, 0, i);
      if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) {
        throw new Error('this device cannot render depth maps (DEPTH_COMPONENT32F layers)');
      }
      gl.clearDepth(1);
      gl.clear(gl.DEPTH_BUFFER_BIT);
      gl.uniformMatrix4fv(uniforms.u_clip_from_local, false, new Float32Array(v.depth_clip));
      gl.uniformMatrix4fv(uniforms.u_cam_from_local, false, new Float32Array(v.table.slice(0, 16)));
      gl.drawElements(gl.TRIANGLES, this.indexCount, gl.UNSIGNED_INT, 0);
    });
    gl.bindVertexArray(null);
    gl.framebufferTextureLayer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, null, 0, 0);
    gl.drawBuffers([gl.COLOR_ATTACHMENT0]);
    gl.readBuffer(gl.COLOR_ATTACHMENT0);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  // Draws the lumigraph into the canvas for `camera` ({fx, fy, cx, cy, width, height}
  // in canvas pixels) at `pose` (cam_from_gpu); `blend`: lumigraph.json's settings,
  // `mode` 0 improved, 1 Buehler, 2 diffuse.
  draw(camera, pose, mode, background) {
    const gl = this.gl, scene = this.scene, blend = scene.blend;
    const buehler = mode === 1;
    const { program, uniforms: u } = this.program(
      buehler ? 'blend-buehler' : 'blend', 'lumigraph.vert', 'lumigraph_web.frag',
      `#define ULR_SELECTION 0\n#define ULR_BUEHLER ${buehler ? 1 : 0}\n`);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, camera.width, camera.height);
    gl.clearColor(background[0], background[1], background[2], 1);
    gl.clearDepth(1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.disable(gl.CULL_FACE);
    const clip = clipAroundSphere(camera, pose, scene.scene.radius, 4);
    gl.useProgram(program);
    gl.uniformMatrix4fv(u.u_clip_from_local, false, clip);
    gl.uniform3fv(u.u_eye, new Float32Array(cameraCenter(pose)));
    gl.uniform1i(u.u_view_count, scene.views.length);
    gl.uniform1i(u.u_mode, mode);
    gl.uniform1f(u.u_alpha, scene.auto_alpha);
    gl.uniform1i(u.u_k, blend.k);
    gl.uniform1i(u.u_occlusion, blend.occlusion ? 1 : 0);
    gl.uniform1f(u.u_depth_epsilon, blend.depth_epsilon);
    gl.uniform1i(u.u_fallback, blend.fallback);
    gl.uniform1f(u.u_border_fade, blend.border_fade);
    gl.uniform1f(u.u_viewer_focal, Math.min(camera.fx, camera.fy));
    gl.uniform1f(u.u_log_budget_odds, 3e38);
    gl.uniform1f(u.u_depth_far, scene.depth_far);
    const textures = [[this.colors, gl.TEXTURE_2D_ARRAY, 'u_colors'], [this.depths, gl.TEXTURE_2D_ARRAY, 'u_depths'],
                      [this.table, gl.TEXTURE_2D, 'u_views']];
    textures.forEach(([texture, target, name], unit) => {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(target, texture);
      gl.uniform1i(u[name], unit);
    });
    gl.bindVertexArray(this.vertexArray);
    gl.drawElements(gl.TRIANGLES, this.indexCount, gl.UNSIGNED_INT, 0);
    gl.bindVertexArray(null);
  }
}
