// view.wgsl — the live view's sphere, appended to ../shaders/onb.wgsl: onb
// render's scene (src/study/render.cpp, shaders/kernels/onb_render.frag) per
// pixel. An orthographic camera looks at the unit sphere, whose radius is 0.9
// of the half-image. Each pixel's normal is the exact sphere point under it,
// the frame comes from onb_basis(view.method, n), and the shading is Lambert
// under an anisotropic GGX lobe stretched along b1 (Burley 2012), or the
// field 0.5 + 0.5 b1.
struct OnbView {
    right: vec4f,   // xyz: world direction of image +x
    up: vec4f,      // xyz: world direction of image up
    forward: vec4f, // xyz: viewing direction (into the scene)
    light: vec4f,   // xyz: unit direction towards the light; w: irradiance
    size: vec2f,    // image width, height in pixels
    method: i32,    // ONB_METHOD_* id
    field: i32,     // 1: draw 0.5 + 0.5 b1
}
@group(0) @binding(0) var<uniform> view: OnbView;

const ONB_VIEW_PI = 3.14159265358979;
const ALPHA_X = 0.2025 / 0.380789; // Burley's roughness 0.45, anisotropic 0.95
const ALPHA_Y = 0.2025 * 0.380789;
const BACKGROUND = vec3f(38.0, 40.0, 46.0) / 255.0;

@vertex
fn onb_view_vertex(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    let p = vec2f(f32((i << 1u) & 2u), f32(i & 2u)); // one triangle over the screen
    return vec4f(p * 2.0 - 1.0, 0.0, 1.0);
}

fn ggx_aniso_d(h: vec3f) -> f32 {
    let s = vec3f(h.x / ALPHA_X, h.y / ALPHA_Y, h.z);
    let q = dot(s, s);
    return 1.0 / (ONB_VIEW_PI * ALPHA_X * ALPHA_Y * q * q);
}

fn ggx_aniso_lambda(w: vec3f) -> f32 {
    let t2 = (ALPHA_X * ALPHA_X * w.x * w.x + ALPHA_Y * ALPHA_Y * w.y * w.y) / max(w.z * w.z, 1e-12);
    return 0.5 * (sqrt(1.0 + t2) - 1.0);
}

fn shade(frame: mat3x3f, n: vec3f) -> vec3f {
    let v = -view.forward.xyz;
    let l = view.light.xyz;
    let nl = max(dot(n, l), 0.0);
    let nv = max(dot(n, v), 1e-4);
    let albedo = vec3f(0.10, 0.17, 0.32);
    let f0 = vec3f(0.95, 0.80, 0.45);
    var colour = albedo * (0.15 + nl * view.light.w / ONB_VIEW_PI);
    if (nl > 0.0) {
        let h = normalize(l + v);
        let d = ggx_aniso_d(onb_to_local(frame, h));
        let g = 1.0 / (1.0 + ggx_aniso_lambda(onb_to_local(frame, l)) + ggx_aniso_lambda(onb_to_local(frame, v)));
        let f = f0 + (1.0 - f0) * pow(1.0 - max(dot(h, v), 0.0), 5.0);
        colour += f * (d * g / (4.0 * nv)) * view.light.w;
    }
    return pow(colour / (1.0 + colour), vec3f(1.0 / 2.2));
}

@fragment
fn onb_view_fragment(@builtin(position) pos: vec4f) -> @location(0) vec4f {
    let half = view.size * 0.5;
    let uv = vec2f(pos.x - half.x, half.y - pos.y) / (0.9 * min(half.x, half.y));
    let r2 = dot(uv, uv);
    if (r2 >= 1.0) {
        return vec4f(BACKGROUND, 1.0);
    }
    let n = normalize(view.right.xyz * uv.x + view.up.xyz * uv.y - view.forward.xyz * sqrt(1.0 - r2));
    let b = onb_basis(view.method, n);
    if (view.field != 0) {
        return vec4f(0.5 + 0.5 * b.b1, 1.0);
    }
    return vec4f(shade(mat3x3f(b.b1, b.b2, n), n), 1.0);
}
