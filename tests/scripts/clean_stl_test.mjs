// --clean-stl's mending (scripts/clean-stl.mjs), on STLs built here: the records it keeps are
// byte for byte the input's, the surface it writes is closed, one part, of the same volume, and
// holds no triangle of zero area.
import assert from "node:assert/strict";
import { test } from "node:test";

import { cleanStl } from "../../scripts/clean-stl.mjs";

// A binary STL of triangles given by their corners; normals (0, 0, 1), attribute t.
function stl(corners) {
  const out = Buffer.alloc(84 + 50 * corners.length);
  out.write("test", 0);
  out.writeUInt32LE(corners.length, 80);
  corners.forEach((tri, t) => {
    const at = 84 + 50 * t;
    out.writeFloatLE(1, at + 8);
    tri.forEach((p, k) => p.forEach((x, j) => out.writeFloatLE(x, at + 12 + 12 * k + 4 * j)));
    out.writeUInt16LE(t, at + 48);
  });
  return out;
}

function records(data) {
  const n = data.readUInt32LE(80);
  assert.equal(data.length, 84 + 50 * n);
  return Array.from({ length: n }, (_, t) => data.subarray(84 + 50 * t, 134 + 50 * t));
}

const corners = (rec) => [0, 1, 2].map((k) => [0, 1, 2].map((j) => rec.readFloatLE(12 + 12 * k + 4 * j)));
const key = (p) => p.join(",");

// Edge uses by direction, zero-area triangles and the signed volume of the surface.
function shape(data) {
  const uses = new Map();
  let flat = 0, volume = 0;
  for (const rec of records(data)) {
    const [a, b, c] = corners(rec);
    const u = a.map((x, j) => b[j] - x), v = a.map((x, j) => c[j] - x);
    const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    if (n.every((x) => x === 0)) flat++;
    volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
    for (const [p, q] of [[a, b], [b, c], [c, a]]) uses.set(`${key(p)}>${key(q)}`, (uses.get(`${key(p)}>${key(q)}`) || 0) + 1);
  }
  let unpaired = 0;
  for (const [edge, n] of uses) {
    const [p, q] = edge.split(">");
    if (n !== 1 || uses.get(`${q}>${p}`) !== 1) unpaired++;
  }
  return { flat, volume, unpaired, triangles: records(data).length };
}

// A tetrahedron whose edge from O to X has a T-junction at its midpoint M, closed by the flat
// triangle (O, X, M): the sliver a boolean leaves where a cut grazes a vertex.
const O = [0, 0, 0], X = [1, 0, 0], Y = [0, 1, 0], Z = [0, 0, 1], M = [0.5, 0, 0];
const tetrahedron = [[O, Y, X], [O, M, Z], [O, Z, Y], [X, Y, Z], [M, X, Z], [O, X, M]];

test("a flat triangle goes and the face across its long edge is split at its middle corner", () => {
  const input = stl(tetrahedron);
  const before = shape(input);
  assert.equal(before.flat, 1);
  assert.equal(before.unpaired, 0);
  const c = cleanStl(input, 0);
  assert.deepEqual([c.needles, c.flat, c.specks], [0, 1, 0]);
  const after = shape(c.data);
  assert.equal(after.flat, 0);
  assert.equal(after.unpaired, 0);  // closed, each edge walked once each way
  assert.equal(after.triangles, 6);
  assert.ok(Math.abs(after.volume - 1 / 6) < 1e-7, `volume ${after.volume}`);
  // The faces not split are the input's records byte for byte, in their order.
  const kept = records(c.data).map((r) => r.toString("hex"));
  const untouched = records(input).filter((_, t) => t !== 0 && t !== 5).map((r) => r.toString("hex"));
  assert.deepEqual(kept.filter((r) => untouched.includes(r)), untouched);
  assert.equal(records(c.data)[0].readUInt16LE(48), 0);  // the split face's attribute kept
  assert.deepEqual(cleanStl(c.data, 0).data, c.data);  // nothing left to do
});

// The same tetrahedron with its face (O, X, Z) poked at B, on the line from O through X beyond
// X: a fold around B whose flat face (X, B, O) has X in the middle. Splitting the face across
// OB at X gives (O, X, Z) back and (X, B, Z), the other way round of the fold's (X, Z, B).
const B = [2, 0, 0];
const fold = [[O, Y, X], [O, Z, Y], [X, Y, Z], [X, B, O], [X, Z, B], [Z, O, B]];

test("a split half that is a face the other way round goes with it: the fold is gone", () => {
  const c = cleanStl(stl(fold), 0);
  assert.deepEqual([c.needles, c.flat, c.specks], [0, 1, 0]);
  const after = shape(c.data);
  assert.deepEqual([after.flat, after.unpaired, after.triangles], [0, 0, 4]);
  assert.ok(Math.abs(after.volume - 1 / 6) < 1e-7, `volume ${after.volume}`);
  assert.ok(!records(c.data).some((r) => corners(r).some((p) => key(p) === key(B))));
});

test("a flat triangle on an open edge is kept as it is, and nothing else changes", () => {
  const input = stl(tetrahedron.slice(1));  // without the face across the flat one
  const c = cleanStl(input, 0);
  assert.deepEqual([c.needles, c.flat, c.specks], [0, 0, 0]);
  assert.equal(c.data, input);
});
