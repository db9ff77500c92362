// sets.js — the page's test vectors: onb check's built-in sets
// (src/vectors/sets.cpp), made the same way in JavaScript. The uniform set
// uses its own generator (a 32-bit hash here, PCG in the C++), and cos and
// sin are the browser's, so the vectors are alike but not the same bits as
// onb check's; both sides of the page's comparison use the same ones.
const f = Math.fround;

// A 32-bit integer hash (lowbias32), for the uniform set.
function hash(v) {
  v ^= v >>> 16; v = Math.imul(v, 0x7feb352d); v ^= v >>> 15; v = Math.imul(v, 0x846ca68b); v ^= v >>> 16;
  return v >>> 0;
}

function uniform(count, seed) {
  const out = [];
  for (let i = 0; i < count; ++i) {
    // z uniform in [-1, 1], phi uniform: uniform on the sphere; double, rounded.
    const u = (hash(2 * i + seed * 0x9e3779b9) + 0.5) / 2 ** 32, w = (hash(2 * i + 1 + seed * 0x9e3779b9) + 0.5) / 2 ** 32;
    const z = 1 - 2 * u, r = Math.sqrt(Math.max(0, 1 - z * z)), phi = 2 * Math.PI * w;
    out.push([f(r * Math.cos(phi)), f(r * Math.sin(phi)), f(z)]);
  }
  return out;
}

function onCircle(z, phi) {
  const r = Math.sqrt(Math.max(0, 1 - z * z));
  return [f(r * Math.cos(phi)), f(r * Math.sin(phi)), z];
}

function southPole(steps = 4096, azimuths = 8) {
  const out = [];
  const golden = 0.6180339887498949;
  for (let k = 0; k < steps; ++k) {
    const z = f(-1 + k * 2 ** -24);
    const shift = (k * golden) % 1;
    for (let j = 0; j < azimuths; ++j) out.push(onCircle(z, (2 * Math.PI * (j + shift)) / azimuths));
  }
  return out;
}

function disc(side = 256) {
  const out = [];
  for (let i = 0; i < side; ++i)
    for (let j = 0; j < side; ++j) {
      const x = f((2 * (j + 0.5)) / side - 1), y = f(1 - (2 * (i + 0.5)) / side);
      const rho2 = x * x + y * y;
      if (rho2 <= 1) out.push([x, y, f(-Math.sqrt(1 - rho2))]);
    }
  return out;
}

function axes() {
  const out = [];
  for (let axis = 0; axis < 3; ++axis)
    for (const one of [1, -1])
      for (const z1 of [0, -0])
        for (const z2 of [0, -0]) {
          const v = [0, 0, 0];
          v[axis] = one; v[(axis + 1) % 3] = z1; v[(axis + 2) % 3] = z2;
          out.push(v);
        }
  return out;
}

function equator() {
  const zs = [0, -0, f(1e-30), f(-1e-30)];
  for (let k = 1; k <= 100; ++k) zs.push(f(k * f(1e-5)), -f(k * f(1e-5)));
  const out = [];
  for (const z of zs) for (let j = 0; j < 64; ++j) out.push(onCircle(z, (2 * Math.PI * j) / 64));
  return out;
}

const paper = () => [[f(0.00038527316), f(0.00038460016), f(-0.99999988079)],
  [f(-0.00019813581), f(-0.00008946839), f(-0.99999988079)]];

// onb check's sets, in its order: [{ name, normals: [[x, y, z], ...] }].
export function builtinSets(uniformCount = 65536, seed = 1) {
  return [
    { name: "uniform", normals: uniform(uniformCount, seed) },
    { name: "paper", normals: paper() },
    { name: "south-pole", normals: southPole() },
    { name: "disc", normals: disc() },
    { name: "axes", normals: axes() },
    { name: "equator", normals: equator() },
  ];
}
