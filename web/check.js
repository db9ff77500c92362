// check.js — onb check in the browser: every method of shaders/onb.wgsl over
// onb check's built-in sets on this browser's WebGPU adapter, compared with
// the float32 reference of onb_ref.js under onb check's rules:
//   exact         every component has the reference's bits (a NaN agrees with any NaN);
//   within bound  hughes-moller and stark always, any method on a device that
//                 rounds otherwise: within the Vulkan precision rules' bound;
//   beyond bound  a component outside that bound: the check fails.
import { METHODS, basis, tolerance, floatBits } from "./onb_ref.js";
import { builtinSets } from "./sets.js";

const WORKGROUP = 64;

async function source(device) {
  const parts = await Promise.all(["../shaders/onb.wgsl", "check.wgsl"].map(async (u) => {
    const r = await fetch(u);
    if (!r.ok) throw new Error(`${u}: HTTP ${r.status}`);
    return r.text();
  }));
  const module = device.createShaderModule({ code: parts.join("") });
  const errors = (await module.getCompilationInfo()).messages.filter((m) => m.type === "error");
  if (errors.length) throw new Error("onb.wgsl: " + errors.map((m) => `${m.lineNum}:${m.linePos} ${m.message}`).join("; "));
  return module;
}

async function frames(device, module, method, input, count) {
  const pipeline = await device.createComputePipelineAsync({
    layout: "auto", compute: { module, entryPoint: "onb_check_frames", constants: { ONB_CHECK_METHOD: method } } });
  const src = device.createBuffer({ size: input.byteLength, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST });
  device.queue.writeBuffer(src, 0, input);
  const size = 24 * count;
  const out = device.createBuffer({ size, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC });
  const read = device.createBuffer({ size, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
  const group = device.createBindGroup({ layout: pipeline.getBindGroupLayout(0), entries: [
    { binding: 0, resource: { buffer: src } }, { binding: 1, resource: { buffer: out } }] });
  const groups = Math.ceil(count / WORKGROUP), x = Math.min(groups, 65535);
  const enc = device.createCommandEncoder();
  const pass = enc.beginComputePass();
  pass.setPipeline(pipeline);
  pass.setBindGroup(0, group);
  pass.dispatchWorkgroups(x, Math.ceil(groups / x));
  pass.end();
  enc.copyBufferToBuffer(out, 0, read, 0, size);
  device.queue.submit([enc.finish()]);
  await read.mapAsync(GPUMapMode.READ);
  const result = new Float32Array(read.getMappedRange().slice(0));
  read.unmap();
  [src, out, read].forEach((b) => b.destroy());
  return result;
}

// One method on one set: counts of components differing and beyond the bound.
function compare(method, normals, device, plant) {
  const row = { frames: normals.length, differ: 0, beyond: 0, firstBeyond: -1 };
  for (let i = 0; i < normals.length; ++i) {
    const [x, y, z] = normals[i];
    const ref = basis(method, x, y, z);
    if (plant && i === 0) ref[0] = -ref[0] || 1; // the self-test: a wrong reference
    for (let c = 0; c < 6; ++c) {
      const d = device[6 * i + c], r = ref[c];
      if (floatBits(d) === floatBits(r) || (Number.isNaN(d) && Number.isNaN(r))) continue;
      row.differ++;
      // A device may round otherwise (fma, a 2.5 ULP division): within the
      // bound; "exact" is for rows without a differing bit.
      if (!(Math.abs(d - r) <= tolerance(method, x, y, z, ref)[c])) {
        if (row.beyond++ === 0) row.firstBeyond = i;
      }
    }
  }
  row.result = row.beyond ? "beyond bound" : row.differ ? "within bound" : "exact";
  return row;
}

// Runs the check; calls onRow(row) as rows come in; returns the rows.
export async function runCheck({ uniformCount = 65536, plant = false, onRow = () => {} } = {}) {
  if (!navigator.gpu) throw new Error("this browser has no WebGPU (navigator.gpu)");
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error("no WebGPU adapter");
  const device = await adapter.requestDevice();
  const module = await source(device);
  const rows = [];
  for (const set of builtinSets(uniformCount)) {
    const input = new Float32Array(set.normals.flat());
    for (let m = 0; m < METHODS.length; ++m) {
      const out = await frames(device, module, m, input, set.normals.length);
      const row = { method: METHODS[m], set: set.name, ...compare(m, set.normals, out, plant && m === 0) };
      rows.push(row);
      onRow(row);
    }
  }
  device.destroy();
  return { rows, adapter: adapterName(adapter) };
}

export function adapterName(adapter) {
  const i = adapter.info || {};
  return [i.vendor, i.architecture, i.device, i.description].filter((s) => s).join(" ") || "unknown adapter";
}

// The one console line of a finished check. With `exact` every row must be
// exact (for an adapter known to round as the reference does, such as CI's
// SwiftShader), not just within bound.
export function verdict(result, exact = false) {
  const bad = result.rows.filter((r) => r.result === "beyond bound");
  if (bad.length)
    return `onb check: FAIL (${bad.length} of ${result.rows.length} rows beyond bound, first ${bad[0].method} on ${bad[0].set})`;
  const inexact = result.rows.filter((r) => r.result !== "exact");
  if (exact && inexact.length)
    return `onb check: FAIL (${inexact.length} of ${result.rows.length} rows not exact, first ${inexact[0].method} on ${inexact[0].set})`;
  return `onb check: pass (${result.rows.length} rows on ${result.adapter})`;
}
