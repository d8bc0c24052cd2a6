// A stand-in for `openscad-wasm.mjs --worker`, for the driver's tests: reads JSON job
// lines on stdin and answers one line each, choosing what to do from "// fake: MODE" in
// the job's .scad like fake-engine.sh (ok, crash, segv, hang, empty; bye: replies, then dies). Every reply's stderr
// names the worker's pid and how many jobs it has served, so tests can see reuse.
import fs from "node:fs";
import readline from "node:readline";

const stl = "solid fake\n facet normal 0 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid fake\n";
let served = 0;
const rl = readline.createInterface({ input: process.stdin });
for await (const line of rl) {
  const job = JSON.parse(line);
  const args = job.args;
  const out = args[args.indexOf("-o") + 1];
  const input = args[args.length - 1];
  const mode = (fs.readFileSync(input, "utf8").match(/^\/\/ fake: *([a-z]+)/m) || [, "ok"])[1];
  served += 1;
  const note = `fake worker pid ${process.pid} job ${served}\n`;
  let code = 0;
  let stderr = note;
  if (mode === "segv") process.kill(process.pid, "SIGSEGV");
  if (mode === "hang") await new Promise(() => setInterval(() => {}, 1000));
  if (mode === "full") { code = 1; stderr += "Error: ENOSPC: no space left on device, write\nStatus: NoError\n"; }
  if (mode === "crash") { code = 1; stderr += `ERROR: Parser error in file "${input}", line 2: syntax error\n`; }
  if (mode === "ok" || mode === "slow" || mode === "bye") fs.writeFileSync(out, stl);
  const reply = JSON.stringify({ id: job.id, code, stdout: "", stderr, seconds: 0 }) + "\n";
  // bye: a good reply, then the worker dies before the next job (as a crash in clean-up would).
  if (mode === "bye") process.stdout.write(reply, () => process.kill(process.pid, "SIGSEGV"));
  else process.stdout.write(reply);
}
