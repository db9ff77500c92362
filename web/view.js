// view.js — the live view: onb render's lit sphere (view.wgsl after
// ../shaders/onb.wgsl), one method at a time, dragged to rotate, with the b1
// field as colour on demand. Logs `onb render: <adapter>, <ms> ms per frame`
// once the first frame is drawn, then `onb seams: <method>/<view>=<centre>,
// <elsewhere>`: onb render's seam measure (src/study/render.cpp
// seam_measure) over the b1 field of the starting method and view (with
// ?seams: of every method and both views), read back from the GPU, so a test
// can hold the page's pixels to `onb render --json`.
import { METHODS } from "./onb_ref.js";
import { adapterName } from "./check.js";

// onb render's cameras (src/study/render.cpp camera()): right, up, forward.
const CAMERAS = {
  side: [[1, 0, 0], [0, 0, 1], [0, 1, 0]],
  below: [[-1, 0, 0], [0, 1, 0], [0, 0, 1]],
};

const norm = (v) => { const l = Math.hypot(...v); return v.map((c) => c / l); };
const add = (a, b, s = 1) => a.map((c, i) => c + s * b[i]);

// Rotates the camera's basis by `dx`, `dy` radians about its up and right axes.
function rotate([r, u, f], dx, dy) {
  const turn = (a, b, t) => [add(a.map((c) => c * Math.cos(t)), b, Math.sin(t)), add(b.map((c) => c * Math.cos(t)), a, -Math.sin(t))];
  [r, f] = turn(r, f, dx);
  [u, f] = turn(u, f, -dy);
  return [norm(r), norm(u), norm(f)];
}

function uniforms(camera, size, method, field) {
  const [r, u, f] = camera;
  const light = norm(add(add(r.map((c) => 0.62 * c), u.map((c) => 0.30 * c)), f.map((c) => -0.72 * c)));
  const data = new ArrayBuffer(80);
  const fl = new Float32Array(data), it = new Int32Array(data);
  fl.set([...r, 0, ...u, 0, ...f, 0, ...light, 6.0, size, size]);
  it[18] = method;
  it[19] = field ? 1 : 0;
  return data;
}

// onb render's seam measure over an RGBA image whose background is opaque:
// the sphere is where the pixel lies within 0.9 of the half-size.
function seamMeasure(rgba, size) {
  const c = size / 2, r = 0.95 * 0.9 * c, row = size / 2 - 1;
  const inside = (x, y) => { const dx = x + 0.5 - c, dy = y + 0.5 - c; return dx * dx + dy * dy <= r * r; };
  let centre = 0, elsewhere = 0;
  for (let y = 0; y + 1 < size; ++y)
    for (let x = 0; x < size; ++x) {
      if (!inside(x, y) || !inside(x, y + 1)) continue;
      const a = 4 * (y * size + x), b = a + 4 * size;
      let jump = 0;
      for (let k = 0; k < 3; ++k) jump = Math.max(jump, Math.abs(rgba[a + k] - rgba[b + k]));
      if (y === row) centre = Math.max(centre, jump / 255);
      else elsewhere = Math.max(elsewhere, jump / 255);
    }
  return { centre, elsewhere };
}

// Draws the sphere into an offscreen rgba8unorm texture and reads it back:
// the pixels the page shows (through a 2D canvas) and measures. The WebGPU
// canvas itself is not used: in headless Chromium 156 on SwiftShader,
// presenting to it loses the device's instance.
async function render(gpu, camera, method, field) {
  const { device, pipeline, group, buffer, texture, read, size } = gpu;
  device.queue.writeBuffer(buffer, 0, uniforms(camera, size, method, field));
  const enc = device.createCommandEncoder();
  const pass = enc.beginRenderPass({ colorAttachments: [{ view: texture.createView(), loadOp: "clear", storeOp: "store" }] });
  pass.setPipeline(pipeline);
  pass.setBindGroup(0, group);
  pass.draw(3);
  pass.end();
  enc.copyTextureToBuffer({ texture }, { buffer: read, bytesPerRow: size * 4 }, [size, size]);
  device.queue.submit([enc.finish()]);
  await read.mapAsync(GPUMapMode.READ);
  const rgba = new Uint8ClampedArray(read.getMappedRange().slice(0));
  read.unmap();
  return rgba;
}

// One console line, `onb seams: <method>/<view>=<centre>,<elsewhere> ...`,
// onb render's seam figures of the b1 field for each method and view given.
async function logSeams(gpu, methods, views) {
  const items = [];
  for (const m of methods)
    for (const v of views) {
      const s = seamMeasure(await render(gpu, CAMERAS[v], m, true), gpu.size);
      items.push(`${METHODS[m]}/${v}=${s.centre.toFixed(3)},${s.elsewhere.toFixed(3)}`);
    }
  console.log(`onb seams: ${items.join(" ")}`);
}

export async function start(params) {
  if (!navigator.gpu) throw new Error("no WebGPU in this browser");
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error("no WebGPU adapter");
  const device = await adapter.requestDevice();
  const code = (await Promise.all(["../shaders/onb.wgsl", "view.wgsl"].map(async (u) => (await fetch(u)).text()))).join("");
  const module = device.createShaderModule({ code });
  const canvas = document.getElementById("view");
  const size = Math.min(2048, Math.max(16, 2 * Math.round(Number(params.get("size") || 512) / 2)));
  canvas.width = canvas.height = size;
  const context = canvas.getContext("2d");
  const pipeline = device.createRenderPipeline({ layout: "auto",
    vertex: { module, entryPoint: "onb_view_vertex" },
    fragment: { module, entryPoint: "onb_view_fragment", targets: [{ format: "rgba8unorm" }] } });
  const buffer = device.createBuffer({ size: 80, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
  const gpu = {
    device, pipeline, buffer, size,
    group: device.createBindGroup({ layout: pipeline.getBindGroupLayout(0), entries: [{ binding: 0, resource: { buffer } }] }),
    texture: device.createTexture({ size: [size, size], format: "rgba8unorm",
      usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC }),
    read: device.createBuffer({ size: size * size * 4, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST }),
  };

  const select = document.getElementById("method"), field = document.getElementById("field");
  METHODS.forEach((m, i) => select.add(new Option(m, i)));
  select.value = String(Math.max(0, METHODS.indexOf(params.get("method") || "branchless")));
  field.checked = params.has("field");
  const viewName = CAMERAS[params.get("view")] ? params.get("view") : "side";
  let camera = CAMERAS[viewName];

  const timing = document.getElementById("timing");
  const times = [];
  let busy = false, again = false, first = true;
  async function draw() {
    const t0 = performance.now();
    const method = Number(select.value);
    const rgba = await render(gpu, camera, method, field.checked);
    context.putImageData(new ImageData(rgba, size, size), 0, 0);
    times.push(performance.now() - t0);
    const recent = times.slice(-20).sort((p, q) => p - q);
    const ms = recent[Math.floor(recent.length / 2)];
    timing.textContent = `${ms.toFixed(1)} ms per frame`;
    if (first) {
      first = false;
      console.log(`onb render: ${adapterName(adapter)}, ${ms.toFixed(1)} ms per frame`);
      await logSeams(gpu, params.has("seams") ? [...METHODS.keys()] : [method],
                     params.has("seams") ? Object.keys(CAMERAS) : [viewName]);
    }
    busy = false;
    if (again) { again = false; request(); }
  }
  // One frame at a time: a request while one draws is kept for after it.
  const request = () => { if (busy) { again = true; return; } busy = true; requestAnimationFrame(draw); };
  select.addEventListener("change", request);
  field.addEventListener("change", request);
  let drag = null;
  canvas.addEventListener("pointerdown", (e) => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    camera = rotate(camera, (e.clientX - drag[0]) * 0.01, (e.clientY - drag[1]) * 0.01);
    drag = [e.clientX, e.clientY];
    request();
  });
  request();
}
