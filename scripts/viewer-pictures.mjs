// The pictures of the assembly sheet, rendered headlessly from viewer.html's own scene:
//   node viewer-pictures.mjs OUT     writes OUT/pictures/exploded.png and piece_NN.png
// Prints one line per picture; exits 2 with one line when chromium cannot start.
import { mkdirSync, renameSync, writeFileSync } from "node:fs";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { launchChromium } from "./chromium.mjs";

const out = process.argv[2];
if (!out) {
  console.error("usage: node viewer-pictures.mjs OUT (the puzzle's output folder, with viewer.html)");
  process.exit(2);
}
let chrome;
try {
  chrome = await launchChromium({ width: 900, height: 640 });  // the exploded view's size
} catch (e) {
  console.error(e.message);
  process.exit(2);
}
const dir = join(out, "pictures");
mkdirSync(dir, { recursive: true });
let code = 0;
try {
  const page = await chrome.browser.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(pathToFileURL(resolve(out, "viewer.html")).href, { waitUntil: "load", timeout: 120000 });
  await page.waitForFunction(() => document.body.dataset.ready === "1", { timeout: 120000 });
  const save = (file, bytes) => {
    const tmp = join(dir, `.${file}.tmp`);
    writeFileSync(tmp, bytes);
    renameSync(tmp, join(dir, file));
    console.log(`pictures/${file}`);
  };
  // The exploded view with its number labels (HTML over the canvas): a screenshot of the page.
  await page.evaluate(() => window.sherd.picture("exploded"));
  await new Promise((r) => setTimeout(r, 150));  // a frame for the labels
  save("exploded.png", await page.screenshot());
  // Each piece alone: the canvas itself, drawn at thumbnail size.
  await page.setViewport({ width: 200, height: 200 });
  const pieces = await page.evaluate(() => window.sherd.parts.filter((p) => p.kind === "piece").map((p) => p.name));
  for (const name of pieces) {
    const url = await page.evaluate((n) => window.sherd.picture(n), name);
    save(`${name}.png`, Buffer.from(url.slice(url.indexOf(",") + 1), "base64"));
  }
  if (errors.length) throw new Error(errors.join(" | "));
} catch (e) {
  console.error(`viewer pictures: ${String(e.message || e).split("\n")[0]}`);
  code = 1;
} finally {
  await chrome.close();
}
process.exit(code);
