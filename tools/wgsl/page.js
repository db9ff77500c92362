// The WebGPU half of chromium_run.py: the same kernels (harness.wgsl after
// onb.wgsl and onb_tangent.wgsl) over the same inputs as wgpu_run.py, each
// result POSTed back as raw u32 words, then one POST to /done naming the
// adapter (or the error).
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

async function compile(device) {
  const text = await Promise.all(SOURCES.map(async (u) => (await fetch(u)).text()));
  const module = device.createShaderModule({ code: text.join("") });
  const errors = (await module.getCompilationInfo()).messages.filter((m) => m.type === "error");
  if (errors.length) throw new Error(errors.map((m) => `${m.lineNum}:${m.linePos} ${m.message}`).join("; "));
  return module;
}

// Dispatches `entry` over `count` items of `input`, returns the u32 output.
async function run(device, module, entry, constants, input, count, perItem) {
  const pipeline = device.createComputePipeline({ layout: "auto", compute: { module, entryPoint: entry, constants } });
  const src = device.createBuffer({ size: input.byteLength, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST });
  device.queue.writeBuffer(src, 0, input);
  const size = 4 * perItem * count;
  const out = device.createBuffer({ size, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC });
  const read = device.createBuffer({ size, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
  const group = device.createBindGroup({
    layout: pipeline.getBindGroupLayout(0),
    entries: [{ binding: 0, resource: { buffer: src } }, { binding: 1, resource: { buffer: out } }],
  });
  const groups = Math.ceil(count / WORKGROUP);
  const x = Math.min(groups, 65535);
  const enc = device.createCommandEncoder();
  const pass = enc.beginComputePass();
  pass.setPipeline(pipeline);
  pass.setBindGroup(0, group);
  pass.dispatchWorkgroups(x, Math.ceil(groups / x));
  pass.end();
  enc.copyBufferToBuffer(out, 0, read, 0, size);
  device.queue.submit([enc.finish()]);
  await read.mapAsync(GPUMapMode.READ);
  const result = read.getMappedRange().slice(0);
  read.unmap();
  [src, out, read].forEach((b) => b.destroy());
  return result;
}

async function main() {
  if (!navigator.gpu) throw new Error("no navigator.gpu (WebGPU disabled?)");
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error("no WebGPU adapter");
  const device = await adapter.requestDevice();
  const module = await compile(device);
  const manifest = await (await fetch("/data/manifest.json")).json();
  const normals = await words("normals.bin"), frames = await words("tangent_in.bin"), packed = await words("words_in.bin");
  for (let m = 0; m < 7; ++m) {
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
