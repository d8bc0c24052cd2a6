// puzzle.glb against the Khronos glTF validator (npm gltf-validator, pinned): no error, no warning.
//   node validate_glb.mjs OUT/puzzle.glb
import { readFileSync } from "node:fs";
import validator from "gltf-validator";

const file = process.argv[2];
const report = await validator.validateBytes(new Uint8Array(readFileSync(file)));
const { numErrors, numWarnings, messages } = report.issues;
for (const m of messages) console.log(`${file}: ${m.code} ${m.message} (${m.pointer || ""})`);
console.log(`glTF validator ${report.validatorVersion}: ${numErrors} errors, ${numWarnings} warnings`);
process.exit(numErrors + numWarnings > 0 ? 1 : 0);
