// onb_ref.js — the reference for the page's check: the eight methods of
// shaders/onb.wgsl in float32 arithmetic, written with Math.fround after every
// operation. For +, -, *, / and sqrt, rounding the double result to float
// gives the correctly rounded float result (a double has more than twice
// float's 24 bits), so these are the bits of the C++ reference
// (src/onb/onb.hpp, -ffp-contract=off) operation for operation. Also the
// Vulkan-rule bound of src/study/tolerance.cpp, for devices that round
// otherwise (a fused multiply-add, a 2.5 ULP division).
const bits = new Uint32Array(1);
const word = new Float32Array(bits.buffer);

// The sign bit of a float (so -0 and negative NaN count as negative).
export function signBit(x) {
  word[0] = x;
  return (bits[0] >>> 31) === 1;
}

export function floatBits(x) {
  word[0] = x;
  return bits[0];
}

export const METHODS = ["branchless", "revised", "frisvad", "hughes-moller", "frisvad-max", "stark", "continuous",
  "branchless-exact"];
// The ONB_METHOD_* ids of onb.wgsl are the indices above.
export const EXACT = [true, true, true, false, true, false, true, true]; // no inverseSqrt

// Each method takes the rounding `f` after every operation: Math.fround for
// the float32 reference, the identity for the exact frame (double along the
// float formula's own branches, tolerance.cpp's exact_frame).
function branchless(f, x, y, z) {
  const s = signBit(z) ? -1 : 1;
  const a = f(-1 / f(s + z));
  const b = f(f(x * y) * a);
  return [f(1 + f(f(f(s * x) * x) * a)), f(s * b), f(-s * x), b, f(s + f(f(y * y) * a)), -y];
}

// onb_branchless_exact: components below 2^-60 become zeros of their sign,
// then branchless. Its correction yields the correctly rounded quotient for
// every seed a conforming division returns (tests/exact_proof.cpp proves it
// over every divisor), which is what f(-1 / d) is here, so the reference
// needs only the result, not the steps.
function branchlessExact(f, x, y, z) {
  const flush = (v) => (Math.abs(v) < 2 ** -60 ? (signBit(v) ? -0 : 0) : v);
  return branchless(f, flush(x), flush(y), flush(z));
}

function revised(f, x, y, z) {
  if (z < 0) {
    const a = f(1 / f(1 - z));
    const b = f(f(x * y) * a);
    return [f(1 - f(f(x * x) * a)), -b, x, b, f(f(f(y * y) * a) - 1), -y];
  }
  const a = f(1 / f(1 + z));
  const b = f(f(-x * y) * a);
  return [f(1 - f(f(x * x) * a)), b, -x, b, f(1 - f(f(y * y) * a)), -y];
}

function frisvadThreshold(f, x, y, z, t) {
  if (z < t) return [0, -1, 0, -1, 0, 0];
  const a = f(1 / f(1 + z));
  const b = f(f(-x * y) * a);
  return [f(1 - f(f(x * x) * a)), b, -x, b, f(1 - f(f(y * y) * a)), -y];
}

const dot = (f, p, q) => f(f(f(p[0] * q[0]) + f(p[1] * q[1])) + f(p[2] * q[2]));
const cross = (f, p, q) => [f(f(p[1] * q[2]) - f(q[1] * p[2])), f(f(p[2] * q[0]) - f(q[2] * p[0])),
  f(f(p[0] * q[1]) - f(q[0] * p[1]))];
const rsqrt = (f, v) => f(1 / f(Math.sqrt(v)));

function hughesMoller(f, x, y, z) {
  let b2 = Math.abs(x) > Math.abs(z) ? [-y, x, 0] : [0, -z, y];
  const r = rsqrt(f, dot(f, b2, b2));
  b2 = b2.map((c) => f(c * r));
  return [...cross(f, b2, [x, y, z]), ...b2];
}

function stark(f, x, y, z) {
  const mx = Math.abs(x), my = Math.abs(y), mz = Math.abs(z);
  const xs = mx < my && mx < mz;
  const ys = !xs && my < mz;
  const e = [xs ? 1 : 0, ys ? 1 : 0, xs || ys ? 0 : 1];
  const v = cross(f, [x, y, z], e);
  const r = rsqrt(f, dot(f, v, v));
  const b1 = v.map((c) => f(c * r));
  return [...b1, ...cross(f, [x, y, z], b1)];
}

// Its two decisions (a tiny d, which square is bigger) are the float ones
// whatever `f` is, as in exact_frame.
function continuous(f, x, y, z) {
  const F = Math.fround, south = z < 0;
  const xx = f(x * x), yy = f(y * y);
  const d = south ? f(xx + yy) : f(1 + z);
  const dFloat = south ? F(F(x * x) + F(y * y)) : F(1 + z);
  const m = south ? f(z - 1) : -1;
  const a = dFloat < 7.888609052210118e-31 ? 0 : f(m / d);
  const b = f(f(x * y) * a);
  const xbig = F(x * x) > F(y * y);
  const v = f((xbig ? yy : xx) * a);
  const r = f(1 + v);
  const o = south ? f(z - v) : f(1 + f((xbig ? xx : yy) * a));
  return [xbig ? o : r, b, -x, b, xbig ? r : o, -y];
}

const T_FRISVAD = Math.fround(-0.9999999), T_MAX = Math.fround(-0.99998796);
const FUNCS = [branchless, revised, (f, x, y, z) => frisvadThreshold(f, x, y, z, T_FRISVAD), hughesMoller,
  (f, x, y, z) => frisvadThreshold(f, x, y, z, T_MAX), stark, continuous, branchlessExact];
const exactly = (v) => v;

// b1, b2 of method id `m` for float n = (x, y, z): six floats.
export function basis(m, x, y, z) {
  return FUNCS[m](Math.fround, x, y, z);
}

// ---- The Vulkan-rule bound (src/study/tolerance.cpp): the method's count
// (derived_count, docs/tolerance.md) plus 0.01, in u per unit of each
// component's magnitude (the formula with every operand made positive), off
// the exact frame; plus the reference's own distance from that frame.
// In METHODS' order, as doubles (hughes-moller 4 + 4 sqrt 2, stark 8 + sqrt 2);
// Tolerance.WebPageHasTheSameCounts compares them with derived_count.
const COUNTS = [9.5, 9.5, 10, 9.65685424949238, 10, 9.414213562373096, 16, 0];
const U = 2 ** -24;

function frisvadShape(x, y, a) {
  const A = Math.abs(a);
  return [1 + x * x * A, Math.abs(x * y) * A, 0, Math.abs(x * y) * A, 1 + y * y * A, 0];
}

function crossMagnitude(p, q) {
  const P = p.map(Math.abs), Q = q.map(Math.abs);
  return [P[1] * Q[2] + P[2] * Q[1], P[2] * Q[0] + P[0] * Q[2], P[0] * Q[1] + P[1] * Q[0]];
}

function magnitude(m, x, y, z, ref) {
  switch (m) {
    case 0: case 1: case 7: return frisvadShape(x, y, 1 / (1 + Math.abs(z)));
    case 2: case 4: return z < (m === 2 ? T_FRISVAD : T_MAX) ? [0, 0, 0, 0, 0, 0] : frisvadShape(x, y, 1 / (1 + z));
    case 3: return [...crossMagnitude(ref.slice(3), [x, y, z]), ...ref.slice(3).map(Math.abs)];
    case 5: return [...ref.slice(0, 3).map(Math.abs), ...crossMagnitude([x, y, z], ref.slice(0, 3))];
    default: {
      const rho2 = x * x + y * y;
      if (z < 0 && Math.fround(rho2) < 7.888609052210118e-31) return [0, 0, 0, 0, 0, 0];
      const A = z < 0 ? (1 - z) / rho2 : 1 / (1 + z);
      const xbig = Math.fround(x * x) > Math.fround(y * y);
      const v = Math.min(x * x, y * y) * A, r = 1 + v;
      const o = z < 0 ? Math.abs(z) + v : 1 + Math.max(x * x, y * y) * A;
      const b = Math.abs(x * y) * A;
      return [xbig ? o : r, b, 0, b, xbig ? r : o, 0];
    }
  }
}

// The largest |device - reference| per component that Vulkan's rules allow.
export function tolerance(m, x, y, z, ref) {
  const exact = FUNCS[m](exactly, x, y, z);
  return magnitude(m, x, y, z, ref).map((v, c) => v * (COUNTS[m] + 0.01) * U + Math.abs(ref[c] - exact[c]));
}
