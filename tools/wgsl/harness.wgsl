// harness.wgsl — the entry points of the WGSL check (tools/wgsl-check.sh),
// appended to onb.wgsl and onb_tangent.wgsl, the way a user's shader is.
// Both harnesses (wgpu_run.py, chromium_run.py's page) run this same source.
// Every value crosses the buffers as u32 bits, so no load or store can touch a
// NaN's payload or a zero's sign. tools/wgsl/onb_wgsl.cpp has the layouts.

override ONB_HARNESS_METHOD: i32 = ONB_METHOD_BRANCHLESS;

@group(0) @binding(0) var<storage, read> onb_harness_in: array<u32>;
@group(0) @binding(1) var<storage, read_write> onb_harness_out: array<u32>;

fn onb_harness_vec3(i: u32) -> vec3f {
    return bitcast<vec3f>(vec3u(onb_harness_in[i], onb_harness_in[i + 1u], onb_harness_in[i + 2u]));
}

fn onb_harness_put3(i: u32, v: vec3f) {
    let u = bitcast<vec3u>(v);
    onb_harness_out[i] = u.x;
    onb_harness_out[i + 1u] = u.y;
    onb_harness_out[i + 2u] = u.z;
}

fn onb_harness_put_frame(i: u32, f: OnbTangentFrame) {
    onb_harness_put3(i, f.n);
    onb_harness_put3(i + 3u, f.t);
    onb_harness_out[i + 6u] = bitcast<u32>(f.w);
}

// The linear invocation index over a 2-D grid of workgroups (more than
// 65535 x 64 vectors need the second dimension).
fn onb_harness_index(g: vec3u, n: vec3u) -> u32 {
    return g.x + g.y * n.x * 64u;
}

// Per vector: the method ONB_HARNESS_METHOD's b1, b2.
@compute @workgroup_size(64)
fn onb_harness_frames(@builtin(global_invocation_id) g: vec3u, @builtin(num_workgroups) n: vec3u) {
    let i = onb_harness_index(g, n);
    if (i >= arrayLength(&onb_harness_in) / 3u) { return; }
    let b = onb_basis(ONB_HARNESS_METHOD, onb_harness_vec3(3u * i));
    onb_harness_put3(6u * i, b.b1);
    onb_harness_put3(6u * i + 3u, b.b2);
}

// Per frame (n, t, w): the 32-bit word, then the 64-bit word (low, high).
@compute @workgroup_size(64)
fn onb_harness_pack(@builtin(global_invocation_id) g: vec3u, @builtin(num_workgroups) n: vec3u) {
    let i = onb_harness_index(g, n);
    if (i >= arrayLength(&onb_harness_in) / 7u) { return; }
    let nn = onb_harness_vec3(7u * i);
    let t = onb_harness_vec3(7u * i + 3u);
    let w = bitcast<f32>(onb_harness_in[7u * i + 6u]);
    onb_harness_out[3u * i] = onb_pack_tangent_frame(nn, t, w);
    let p = onb_pack_tangent_frame64(nn, t, w);
    onb_harness_out[3u * i + 1u] = p.x;
    onb_harness_out[3u * i + 2u] = p.y;
}

// Per 64-bit word (low, high): the 32-bit unpack of the low word, then the
// 64-bit unpack, n, t, w each.
@compute @workgroup_size(64)
fn onb_harness_unpack(@builtin(global_invocation_id) g: vec3u, @builtin(num_workgroups) n: vec3u) {
    let i = onb_harness_index(g, n);
    if (i >= arrayLength(&onb_harness_in) / 2u) { return; }
    let p = vec2u(onb_harness_in[2u * i], onb_harness_in[2u * i + 1u]);
    onb_harness_put_frame(14u * i, onb_unpack_tangent_frame(p.x));
    onb_harness_put_frame(14u * i + 7u, onb_unpack_tangent_frame64(p));
}
