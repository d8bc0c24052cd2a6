// --clean-stl=V of scripts/openscad-wasm.mjs: no needles, no flat triangles, no specks.
//
// Engines leave needles (triangles with two corners at one point, which slicers and mesh
// checkers count as non-manifold edges), flat triangles (three distinct corners on one line,
// a float step apart where a cut grazes a vertex: zero area, counted the same) and specks
// (parts, joined by edges, under V mm³: slivers where a cut grazes a surface). sherd's render
// mends the same in every STL it gets (pipeline.cpp, mend_flat_triangles in weld.cpp); this
// does it here, keeping the header and every other record byte for byte, so that an STL
// rendered by the output folder's Makefile, which runs this command, is byte-identical to the
// one sherd rendered.

// The three corners lie exactly on one line: (b - a) x (c - a) is 0 as checkers compute it.
function isFlat(tri, pos, t) {
  const a = 3 * tri[3 * t], b = 3 * tri[3 * t + 1], c = 3 * tri[3 * t + 2];
  if (a === b || b === c || a === c) return false;
  const ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
  const vx = pos[c] - pos[a], vy = pos[c + 1] - pos[a + 1], vz = pos[c + 2] - pos[a + 2];
  return uy * vz - uz * vy === 0 && uz * vx - ux * vz === 0 && ux * vy - uy * vx === 0;
}

// Each flat triangle goes, and the triangle across its longest edge is split at the flat
// one's middle corner into two, the first in its place and the second appended: the surface
// stays closed and covers the same points; a half that is an existing triangle the other way
// round goes with that triangle. One whose longest edge is not shared by exactly one
// other triangle, the other way round, is kept. The same steps as mend_flat_triangles (C++).
function mendFlat(tri, src, fresh, alive, pos) {
  let queue = [];
  for (let t = 0; t < src.length; t++) if (alive[t] && isFlat(tri, pos, t)) queue.push(t);
  if (queue.length === 0) return 0;
  const nv = pos.length / 3;
  const walks = new Map();  // directed edge u -> v: the triangles that walk it
  const edges = (t, add) => {
    for (let k = 0; k < 3; k++) {
      const key = tri[3 * t + k] * nv + tri[3 * t + (k + 1) % 3];
      let list = walks.get(key);
      if (!list) walks.set(key, (list = []));
      if (add) list.push(t);
      else list.splice(list.indexOf(t), 1);
    }
  };
  // Only the triangles around the corners the mending looks at are indexed (a core has
  // hundreds of thousands): an edge's walkers are all indexed once one of its ends is.
  const indexed = new Uint8Array(nv);
  const listed = [];  // per triangle: its edges are in walks
  const index = (v) => {
    if (indexed[v]) return;
    indexed[v] = 1;
    for (let t = 0; t < src.length; t++)
      if (alive[t] && !listed[t] && (tri[3 * t] === v || tri[3 * t + 1] === v || tri[3 * t + 2] === v)) {
        listed[t] = 1;
        edges(t, true);
      }
  };
  const walkers = (u, v) => {
    index(u);
    return walks.get(u * nv + v) || [];
  };
  const add = (t) => {
    listed[t] = 1;
    edges(t, true);
  };
  {
    // The corners of every flat triangle at once, in one pass.
    for (const t of queue) for (let k = 0; k < 3; k++) indexed[tri[3 * t + k]] = 1;
    for (let t = 0; t < src.length; t++)
      if (alive[t] && (indexed[tri[3 * t]] || indexed[tri[3 * t + 1]] || indexed[tri[3 * t + 2]])) add(t);
  }
  let mended = 0;
  for (let round = 0; queue.length && round < 8; round++) {
    const before = mended;
    const next = [];
    for (const t of queue) {
      if (!alive[t] || !isFlat(tri, pos, t)) continue;
      const c = [tri[3 * t], tri[3 * t + 1], tri[3 * t + 2]];
      let longest = 0, most = -1;
      for (let k = 0; k < 3; k++) {
        const p = 3 * c[k], q = 3 * c[(k + 1) % 3];
        const dx = pos[q] - pos[p], dy = pos[q + 1] - pos[p + 1], dz = pos[q + 2] - pos[p + 2];
        const l = dx * dx + dy * dy + dz * dz;
        if (l > most) (most = l), (longest = k);
      }
      const x = c[longest], y = c[(longest + 1) % 3], m = c[(longest + 2) % 3];
      const across = walkers(y, x);
      if (across.length !== 1 || walkers(x, y).length !== 1 || !alive[across[0]]) {
        next.push(t);
        continue;
      }
      const n = across[0];
      let at = 0;
      while (!(tri[3 * n + at] === y && tri[3 * n + (at + 1) % 3] === x)) at++;
      const d = tri[3 * n + (at + 2) % 3];
      index(d);
      edges(t, false);
      edges(n, false);
      alive[t] = 0;
      tri[3 * n] = y, tri[3 * n + 1] = m, tri[3 * n + 2] = d;
      fresh[n] = 1;
      tri.push(m, x, d);
      src.push(src[n]);
      fresh.push(1);
      alive.push(1);
      const second = src.length - 1;
      edges(n, true);
      add(second);
      mended++;
      for (const half of [n, second]) {
        // A half that is an existing triangle the other way round (a fold: the flat one's
        // long corner had only three triangles) goes with it: the pair covered nothing.
        const h = [tri[3 * half], tri[3 * half + 1], tri[3 * half + 2]];
        let twin = -1;
        for (const o of walkers(h[1], h[0]))
          if (o !== half && [0, 1, 2].some((k) => tri[3 * o + k] === h[2])) twin = o;
        if (twin >= 0) {
          edges(half, false);
          edges(twin, false);
          alive[half] = alive[twin] = 0;
        } else if (isFlat(tri, pos, half)) {
          next.push(half);
        }
      }
    }
    if (mended === before) break;
    queue = next;
  }
  return mended;
}

// Returns the STL and what went: { data, needles, flat, specks }.
export function cleanStl(data, speckVolume) {
  const n = data.length >= 84 ? data.readUInt32LE(80) : -1;
  if (n < 0 || data.length !== 84 + 50 * n) return { data, needles: 0, flat: 0, specks: 0 };
  // Positions welded bitwise, -0 as +0 (sherd's weld.cpp).
  const ids = new Map();
  const pos = [];
  const tri = [];
  const view = new DataView(data.buffer, data.byteOffset, data.length);
  for (let t = 0; t < n; t++)
    for (let k = 0; k < 3; k++) {
      const at = 84 + 50 * t + 12 + 12 * k;
      const x = view.getFloat32(at, true) + 0, y = view.getFloat32(at + 4, true) + 0, z = view.getFloat32(at + 8, true) + 0;
      const key = `${x},${y},${z}`;
      let id = ids.get(key);
      if (id === undefined) {
        id = pos.length / 3;
        ids.set(key, id);
        pos.push(x, y, z);
      }
      tri.push(id);
    }
  const src = Array.from({ length: n }, (_, t) => t);  // the record a triangle's normal comes from
  const fresh = new Array(n).fill(0);  // its record is written anew (a split's halves)
  const alive = new Array(n).fill(1);
  let needles = 0;
  for (let t = 0; t < n; t++) {
    const a = tri[3 * t], b = tri[3 * t + 1], c = tri[3 * t + 2];
    if (a === b || b === c || a === c) {
      alive[t] = 0;
      needles++;
    }
  }
  const flat = mendFlat(tri, src, fresh, alive, pos);
  const count = src.length;
  // Parts: triangles that share an edge (topology.cpp), numbered by their first triangle.
  const parent = new Int32Array(count).map((_, i) => i);
  const find = (a) => {
    while (parent[a] !== a) a = parent[a] = parent[parent[a]];
    return a;
  };
  const firstUse = new Map();
  for (let t = 0; t < count; t++) {
    if (!alive[t]) continue;
    for (let k = 0; k < 3; k++) {
      const u = tri[3 * t + k], v = tri[3 * t + (k + 1) % 3];
      const key = u < v ? u * 4294967296 + v : v * 4294967296 + u;
      const other = firstUse.get(key);
      if (other === undefined) firstUse.set(key, t);
      else {
        const ra = find(t), rb = find(other);
        if (ra !== rb) parent[Math.max(ra, rb)] = Math.min(ra, rb);
      }
    }
  }
  // Each part's volume as measure.cpp sums it: tetrahedra against its first corner.
  const volume = new Map();
  const ref = new Map();
  for (let t = 0; t < count; t++) {
    if (!alive[t]) continue;
    const r = find(t);
    if (!ref.has(r)) ref.set(r, tri[3 * t]);
    const o = 3 * ref.get(r);
    const p = [0, 1, 2].map((k) => 3 * tri[3 * t + k]);
    const ax = pos[p[0]] - pos[o], ay = pos[p[0] + 1] - pos[o + 1], az = pos[p[0] + 2] - pos[o + 2];
    const bx = pos[p[1]] - pos[o], by = pos[p[1] + 1] - pos[o + 1], bz = pos[p[1] + 2] - pos[o + 2];
    const cx = pos[p[2]] - pos[o], cy = pos[p[2] + 1] - pos[o + 1], cz = pos[p[2] + 2] - pos[o + 2];
    const v = ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
    volume.set(r, (volume.get(r) || 0) + v);
  }
  let specks = 0;
  const speck = new Set();
  for (const [r, v] of volume)
    if (Math.abs(v / 6) < speckVolume) speck.add(r);
  if (speck.size < volume.size) {  // a mesh of specks only is kept as it is
    specks = speck.size;
    for (let t = 0; t < count; t++) if (alive[t] && speck.has(find(t))) alive[t] = 0;
  }
  if (needles === 0 && specks === 0 && flat === 0) return { data, needles, flat, specks };
  let kept = 0;
  for (let t = 0; t < count; t++) kept += alive[t];
  const out = Buffer.alloc(84 + 50 * kept);
  data.copy(out, 0, 0, 80);
  out.writeUInt32LE(kept, 80);
  for (let t = 0, at = 84; t < count; t++) {
    if (!alive[t]) continue;
    const from = 84 + 50 * src[t];
    if (!fresh[t]) {
      data.copy(out, at, from, from + 50);
    } else {  // a split's half: its face's normal and attribute, its own corners
      data.copy(out, at, from, from + 12);
      for (let k = 0; k < 3; k++)
        for (let j = 0; j < 3; j++) out.writeFloatLE(pos[3 * tri[3 * t + k] + j], at + 12 + 12 * k + 4 * j);
      data.copy(out, at + 48, from + 48, from + 50);
    }
    at += 50;
  }
  return { data: out, needles, flat, specks };
}
