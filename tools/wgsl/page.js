// The WebGPU half of chromium_run.py: the same kernels (harness.wgsl after
// onb.wgsl and onb_tangent.wgsl) over the same inputs as wgpu_run.py, each
// result POSTed back as raw u32 words, then one POST to /done naming the
// adapter (or the error).
import { compileModule, dispatch } from "/web/webgpu.js";

const SOURCES = ["/shaders/onb.wgsl", "/shaders/onb_tangent.wgsl", "/tools/wgsl/harness.wgsl"];
const WORKGROUP = 64;

async function post(path, body) {
  const r = await fetch(path, { method: "POST", body });
  if (!r.ok) throw new Error(`POST ${path}: ${r.status}`);
}

async function words(name) {
  const r = await fetch(`/data/${name}`);
  if (!r.ok) throw new Error(`GET /data/${name}: ${r.status}`);
  return new Uint32Array(await r.arrayBuffer());
}

// Dispatches `entry` over `count` items of `input`, returns the u32 output.
async function run(device, module, entry, constants, input, count, perItem) {
  return dispatch(device, module, { entry, constants, input, count, bytesPerItem: 4 * perItem, workgroup: WORKGROUP });
}

async function main() {
  if (!navigator.gpu) throw new Error("no navigator.gpu (WebGPU disabled?)");
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error("no WebGPU adapter");
  const device = await adapter.requestDevice();
  const module = await compileModule(device, SOURCES, "WGSL harness");
  const manifest = await (await fetch("/data/manifest.json")).json();
  const normals = await words("normals.bin"), frames = await words("tangent_in.bin"), packed = await words("words_in.bin");
  for (const { id: m } of manifest.methods) { // every method of onb::method_table
    await post(`/result/frames_${m}.bin`,
      await run(device, module, "onb_harness_frames", { ONB_HARNESS_METHOD: m }, normals, manifest.vectors, 6));
    await post(`/result/pack_${m}.bin`,
      await run(device, module, "onb_harness_pack", { ONB_TANGENT_REFERENCE: m }, frames, manifest.tangent_frames, 3));
    await post(`/result/unpack_${m}.bin`,
      await run(device, module, "onb_harness_unpack", { ONB_TANGENT_REFERENCE: m }, packed, manifest.words, 14));
  }
  const i = adapter.info;
  const browser = (navigator.userAgent.match(/Chrom(e|ium)\/[\d.]+/) || ["unknown browser"])[0];
  return `${i.vendor} ${i.architecture} (${i.description || i.device || "no description"}), ${browser}`;
}

main().then(
  async (adapter) => {
    document.getElementById("status").textContent = "done";
    await post("/done", JSON.stringify({ adapter }));
  },
  async (e) => {
    console.log(`onb-wgsl: ${e}`);
    await post("/done", JSON.stringify({ error: String(e) }));
  });
