// check.js — onb check in the browser: every method of shaders/onb.wgsl over
// onb check's built-in sets on this browser's WebGPU adapter, compared with
// the float32 reference of onb_ref.js under onb check's rules:
//   exact         every component has the reference's bits (a NaN agrees with any NaN);
//   within bound  hughes-moller and stark always, any method on a device that
//                 rounds otherwise: within the Vulkan precision rules' bound;
//   beyond bound  a component outside that bound: the check fails.
import { METHODS, basis, tolerance, floatBits } from "./onb_ref.js";
import { builtinSets } from "./sets.js";
import { compileModule, dispatch } from "./webgpu.js";

const WORKGROUP = 64;

async function frames(device, module, method, input, count) {
  return new Float32Array(await dispatch(device, module, { entry: "onb_check_frames", constants: { ONB_CHECK_METHOD: method },
    input, count, bytesPerItem: 24, workgroup: WORKGROUP }));
}

// One method on one set: counts of components differing and beyond the bound.
function compare(method, normals, device, plant) {
  const row = { frames: normals.length, differ: 0, beyond: 0, firstBeyond: -1 };
  for (let i = 0; i < normals.length; ++i) {
    const [x, y, z] = normals[i];
    const ref = basis(method, x, y, z);
    const bound = tolerance(method, x, y, z, ref); // from the true reference, before any plant
    if (plant && i === 0) ref[0] = -ref[0] || 1; // the self-test: a wrong reference
    for (let c = 0; c < 6; ++c) {
      const d = device[6 * i + c], r = ref[c];
      if (floatBits(d) === floatBits(r) || (Number.isNaN(d) && Number.isNaN(r))) continue;
      row.differ++;
      // A device may round otherwise (fma, a 2.5 ULP division): within the
      // bound; "exact" is for rows without a differing bit.
      if (!(Math.abs(d - r) <= bound[c])) {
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
  const module = await compileModule(device, ["../shaders/onb.wgsl", "check.wgsl"], "onb.wgsl");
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
