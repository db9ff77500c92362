// webgpu.js — the two WebGPU steps the page's check (check.js) and the WGSL
// harness (tools/wgsl/page.js) share: one module from WGSL sources, and one
// compute dispatch of an entry point over input → output storage buffers.

// Fetches `urls`, joins them into one module; throws on HTTP or compile errors.
export async function compileModule(device, urls, label) {
  const parts = await Promise.all(urls.map(async (u) => {
    const r = await fetch(u);
    if (!r.ok) throw new Error(`${u}: HTTP ${r.status}`);
    return r.text();
  }));
  const module = device.createShaderModule({ code: parts.join("") });
  const errors = (await module.getCompilationInfo()).messages.filter((m) => m.type === "error");
  if (errors.length) throw new Error(`${label}: ` + errors.map((m) => `${m.lineNum}:${m.linePos} ${m.message}`).join("; "));
  return module;
}

// Runs `entry` with @binding(0) = input and @binding(1) = output over `count`
// items of `bytesPerItem` output bytes, in workgroups of `workgroup`
// (the shader's @workgroup_size); returns the output as an ArrayBuffer.
export async function dispatch(device, module, { entry, constants, input, count, bytesPerItem, workgroup }) {
  const pipeline = await device.createComputePipelineAsync({ layout: "auto", compute: { module, entryPoint: entry, constants } });
  const src = device.createBuffer({ size: input.byteLength, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST });
  device.queue.writeBuffer(src, 0, input);
  const size = bytesPerItem * count;
  const out = device.createBuffer({ size, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC });
  const read = device.createBuffer({ size, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
  const group = device.createBindGroup({ layout: pipeline.getBindGroupLayout(0), entries: [
    { binding: 0, resource: { buffer: src } }, { binding: 1, resource: { buffer: out } }] });
  const groups = Math.ceil(count / workgroup), x = Math.min(groups, 65535);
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
