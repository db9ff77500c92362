// check.wgsl — the page's kernel, appended to ../shaders/onb.wgsl: the method
// ONB_CHECK_METHOD's b1, b2 per vector, every value as u32 bits.
override ONB_CHECK_METHOD: i32 = ONB_METHOD_BRANCHLESS;

@group(0) @binding(0) var<storage, read> onb_check_in: array<u32>;
@group(0) @binding(1) var<storage, read_write> onb_check_out: array<u32>;

@compute @workgroup_size(64)
fn onb_check_frames(@builtin(global_invocation_id) g: vec3u, @builtin(num_workgroups) n: vec3u) {
    let i = g.x + g.y * n.x * 64u;
    if (i >= arrayLength(&onb_check_in) / 3u) { return; }
    let v = bitcast<vec3f>(vec3u(onb_check_in[3u * i], onb_check_in[3u * i + 1u], onb_check_in[3u * i + 2u]));
    let b = onb_basis(ONB_CHECK_METHOD, v);
    let o = 6u * i;
    let b1 = bitcast<vec3u>(b.b1);
    let b2 = bitcast<vec3u>(b.b2);
    onb_check_out[o] = b1.x; onb_check_out[o + 1u] = b1.y; onb_check_out[o + 2u] = b1.z;
    onb_check_out[o + 3u] = b2.x; onb_check_out[o + 4u] = b2.y; onb_check_out[o + 5u] = b2.z;
}
