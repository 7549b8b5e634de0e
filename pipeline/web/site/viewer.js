// The page: loads lumigraph.json, the shaders, the proxy and the views (with a bar of
// bytes), then draws on demand as the user orbits (drag), zooms (wheel, pinch) and pans
// (right or shift drag, two fingers). `?test=1` is the test hook: it draws each of the
// export's held-out cameras at its own size, posts the pixels and what the page logged
// to the serving test, and times a few frames.
import { LumigraphGl, cameraCenter } from './lumigraph_gl.js';
import { parseGlb } from './glb.js';

const params = new URLSearchParams(location.search);
const testing = params.get('test') === '1';
const logged = [];  // errors and warnings, for the test hook
for (const level of ['error', 'warn']) {
  const original = console[level].bind(console);
  console[level] = (...args) => { logged.push(`${level}: ${args.join(' ')}`); original(...args); };
}
window.addEventListener('error', (e) => logged.push(`error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => logged.push(`error: ${e.reason}`));

const $ = (id) => document.getElementById(id);

function showMessage(text) {
  $('loading').hidden = true;
  $('message').hidden = false;
  $('message').textContent = text;
}

// Bytes so far against the export's total, for the loading bar.
class LoadProgress {
  constructor(total) { this.total = total; this.done = 0; }
  add(n) {
    this.done += n;
    const mb = (x) => (x / 1e6).toFixed(1);
    $('progress-fill').style.width = `${Math.min(100, 100 * this.done / Math.max(this.total, 1))}%`;
    $('progress-text').textContent = `Loading ${mb(this.done)} of ${mb(this.total)} MB`;
  }
}

async function fetchBytes(url, progress) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  const reader = response.body.getReader();
  const chunks = [];
  let length = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    chunks.push(value);
    length += value.length;
    if (progress) progress.add(value.length);
  }
  const out = new Uint8Array(length);
  let at = 0;
  for (const c of chunks) { out.set(c, at); at += c.length; }
  return out;
}

async function fetchText(url, progress) { return new TextDecoder().decode(await fetchBytes(url, progress)); }

async function decodeImage(bytes, type) {
  return createImageBitmap(new Blob([bytes], { type }),
    { premultiplyAlpha: 'none', colorSpaceConversion: 'none', imageOrientation: 'none' });
}

// Runs `task` over 0..count-1, at most `width` at once.
async function inParallel(count, width, task) {
  let next = 0;
  const worker = async () => { while (next < count) await task(next++); };
  await Promise.all(Array.from({ length: Math.min(width, count) }, worker));
}

// The orbit camera round the scene centre (the GPU frame's origin), `up` as the scene's.
class Orbit {
  constructor(scene) {
    this.up = scene.scene.up;
    const u = this.up;
    const a = Math.abs(u[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
    this.e1 = normalize(cross(a, u));
    this.e2 = cross(u, this.e1);
    const start = scene.test_cameras.length > 0 ? scene.test_cameras[0] : scene.views[0];
    this.startEye = start.center;
    this.fovY = 2 * Math.atan(start.height / (2 * start.fy));
    this.reset();
  }
  reset() {
    const c = this.startEye;
    this.target = [0, 0, 0];
    this.distance = Math.hypot(c[0], c[1], c[2]);
    const z = dot(c, this.up) / this.distance;
    this.elevation = Math.asin(Math.max(-1, Math.min(1, z)));
    this.azimuth = Math.atan2(dot(c, this.e2), dot(c, this.e1));
  }
  eye() {
    const ce = Math.cos(this.elevation), d = this.distance;
    return [0, 1, 2].map((k) => this.target[k] + d * (ce * Math.cos(this.azimuth) * this.e1[k] +
      ce * Math.sin(this.azimuth) * this.e2[k] + Math.sin(this.elevation) * this.up[k]));
  }
  // cam_from_gpu: x right, y down, z forward.
  pose() {
    const eye = this.eye();
    const z = normalize(sub(this.target, eye));
    const down = [-this.up[0], -this.up[1], -this.up[2]];
    const y = normalize(sub(down, scale(z, dot(down, z))));
    const x = cross(y, z);
    const rotation = [...x, ...y, ...z];
    return { rotation, translation: [-dot(x, eye), -dot(y, eye), -dot(z, eye)] };
  }
  camera(width, height) {
    const f = height / (2 * Math.tan(this.fovY / 2));
    return { fx: f, fy: f, cx: width / 2, cy: height / 2, width, height };
  }
  rotate(dx, dy) {
    this.azimuth -= dx * 0.008;
    this.elevation = Math.max(-1.5, Math.min(1.5, this.elevation + dy * 0.008));
  }
  zoom(factor) { this.distance = Math.max(1e-3, this.distance * factor); }
  pan(dx, dy, height) {
    const pose = this.pose(), R = pose.rotation;
    const perPixel = this.distance * 2 * Math.tan(this.fovY / 2) / height;
    for (let k = 0; k < 3; ++k) this.target[k] += (-dx * R[k] - dy * R[3 + k]) * perPixel;
  }
}
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const normalize = (a) => scale(a, 1 / Math.hypot(a[0], a[1], a[2]));

async function load(gl, progress) {
  const scene = JSON.parse(await fetchText('lumigraph.json'));
  progress.total = scene.download_bytes;
  $('about').textContent = scene.about;
  document.title = `${scene.title} - lumigraph`;
  $('title').textContent = scene.title;
  const shaders = {};
  await Promise.all(scene.shaders.map(async (f) => { shaders[f] = await fetchText(`shaders/${f}`, progress); }));
  const lumigraph = new LumigraphGl(gl, scene, shaders);
  lumigraph.setMesh(parseGlb((await fetchBytes(scene.mesh, progress)).buffer));
  await inParallel(scene.views.length, 6, async (i) => {
    const v = scene.views[i];
    const [photo, mask] = await Promise.all([
      fetchBytes(v.image, progress).then((b) => decodeImage(b, 'image/jpeg')),
      v.mask ? fetchBytes(v.mask, progress).then((b) => decodeImage(b, 'image/png')) : null]);
    lumigraph.setView(i, photo, mask);
    photo.close();
    if (mask) mask.close();
  });
  lumigraph.finishLoading();
  return { scene, lumigraph };
}

function fitCanvas(canvas) {
  // Device pixels, capped near 2 megapixels so a phone's dense screen stays fluid.
  const ratio = Math.min(window.devicePixelRatio || 1,
    Math.sqrt(2e6 / Math.max(1, canvas.clientWidth * canvas.clientHeight)));
  canvas.width = Math.max(1, Math.round(canvas.clientWidth * ratio));
  canvas.height = Math.max(1, Math.round(canvas.clientHeight * ratio));
}

function interactive(canvas, gl, scene, lumigraph) {
  const orbit = new Orbit(scene);
  let mode = 0, pending = false, frames = 0, since = performance.now();
  const background = [0.125, 0.125, 0.125];
  const redraw = () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      fitCanvas(canvas);
      lumigraph.draw(orbit.camera(canvas.width, canvas.height), orbit.pose(), mode, background);
      ++frames;
      const now = performance.now();
      if (now - since > 500) {
        $('fps').textContent = `${(1000 * frames / (now - since)).toFixed(1)} fps, ${canvas.width}x${canvas.height}`;
        frames = 0;
        since = now;
      }
    });
  };
  $('mode').addEventListener('change', (e) => { mode = Number(e.target.value); redraw(); });
  $('reset').addEventListener('click', () => { orbit.reset(); redraw(); });
  window.addEventListener('resize', redraw);
  const pointers = new Map();
  let pinch = 0;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, button: e.button, shift: e.shiftKey });
  });
  const release = (e) => { pointers.delete(e.pointerId); pinch = 0; };
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', release);
  canvas.addEventListener('pointermove', (e) => {
    const p = pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    p.x = e.clientX;
    p.y = e.clientY;
    if (pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const spread = Math.hypot(a.x - b.x, a.y - b.y);
      if (pinch > 0) orbit.zoom(pinch / Math.max(spread, 1));
      pinch = spread;
      orbit.pan(dx / 2, dy / 2, canvas.clientHeight);
    } else if (p.button === 2 || p.shift) {
      orbit.pan(dx, dy, canvas.clientHeight);
    } else {
      orbit.rotate(dx, dy);
    }
    redraw();
  });
  canvas.addEventListener('wheel', (e) => { e.preventDefault(); orbit.zoom(Math.exp(e.deltaY * 0.001)); redraw(); },
    { passive: false });
  redraw();
}

// The test hook: each held-out camera at its own size in each blend mode (`?modes=0,1,2`),
// pixels posted bottom row first (as readPixels gives them) as capture mode * cameras +
// camera, then the time of a few frames and what the page logged.
async function runTests(canvas, gl, scene, lumigraph, loadMs) {
  const post = (path, body, headers = {}) => fetch(path, { method: 'POST', body, headers });
  const background = [0, 0, 0];
  const modes = (params.get('modes') || '0').split(',').map(Number);
  const cameras = scene.test_cameras;
  for (const mode of modes) {
    for (let i = 0; i < cameras.length; ++i) {
      const c = cameras[i];
      canvas.width = c.width;
      canvas.height = c.height;
      canvas.style.width = `${c.width}px`;
      canvas.style.height = `${c.height}px`;
      lumigraph.draw(c, c, mode, background);
      const pixels = new Uint8Array(c.width * c.height * 4);
      gl.readPixels(0, 0, c.width, c.height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      await post(`/__test/capture/${mode * cameras.length + i}`, pixels,
        { 'X-Width': String(c.width), 'X-Height': String(c.height) });
    }
  }
  const frames = Number(params.get('frames') || 10);
  let ms = 0;
  if (cameras.length > 0 && frames > 0) {
    const c = cameras[0], pixel = new Uint8Array(4);
    lumigraph.draw(c, c, modes[0], background);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
    const start = performance.now();
    for (let f = 0; f < frames; ++f) {
      lumigraph.draw(c, c, modes[0], background);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);  // waits for the frame
    }
    ms = (performance.now() - start) / frames;
  }
  await post('/__test/done', JSON.stringify({ logged, ms_per_frame: ms, load_ms: loadMs,
    renderer: gl.getParameter(gl.RENDERER), width: canvas.width, height: canvas.height }));
}

async function main() {
  const canvas = $('view');
  if (testing) document.body.classList.add('bare');
  const gl = canvas.getContext('webgl2', { antialias: false, alpha: false, depth: true, preserveDrawingBuffer: testing,
    powerPreference: 'high-performance' });
  if (!gl) {
    showMessage('This lumigraph needs WebGL2, which this browser or device does not offer. ' +
      'Try a current Firefox, Chrome or Safari, or turn on hardware acceleration.');
    if (testing) await fetch('/__test/done', { method: 'POST', body: JSON.stringify({ logged: ['error: no WebGL2'] }) });
    return;
  }
  const start = performance.now();
  try {
    const { scene, lumigraph } = await load(gl, new LoadProgress(0));
    $('loading').hidden = true;
    if (testing) await runTests(canvas, gl, scene, lumigraph, performance.now() - start);
    else interactive(canvas, gl, scene, lumigraph);
  } catch (e) {
    showMessage(`Cannot show this lumigraph: ${e.message}`);
    console.error(e.message);
    if (testing) await fetch('/__test/done', { method: 'POST', body: JSON.stringify({ logged }) });
  }
}

main();
