// Writes the Stanford bunny of the npm package `bunny` (a real scan, public
// domain, with holes in its base) as an OBJ file: node scripts/bunny-obj.cjs OUT.obj
const fs = require("fs");
const path = require("path");
const bunny = require(path.join(__dirname, "..", "node_modules", "bunny"));
const out = process.argv[2];
if (!out) { console.error("usage: node scripts/bunny-obj.cjs OUT.obj"); process.exit(2); }
const lines = ["# Stanford bunny, from the npm package bunny"];
for (const p of bunny.positions) lines.push(`v ${p[0]} ${p[1]} ${p[2]}`);
for (const c of bunny.cells) lines.push(`f ${c[0] + 1} ${c[1] + 1} ${c[2] + 1}`);
fs.writeFileSync(out, lines.join("\n") + "\n");
