// A file (HTML or SVG) shot to PNG by headless chromium:
//   node scripts/paper/screenshot.mjs IN.html OUT.png [WIDTH] [full]
// "full" shoots the whole page, not only the first screen; "Y:H" the band of the page H
// pixels tall from Y down.
import { pathToFileURL } from "node:url";
import { resolve } from "node:path";
import { launchChromium } from "../chromium.mjs";

const [input, output, width = "1280", full = ""] = process.argv.slice(2);
if (!input || !output) {
  console.error("usage: node scripts/paper/screenshot.mjs IN.html OUT.png [WIDTH] [full]");
  process.exit(2);
}
const { browser, close } = await launchChromium({ width: Number(width), height: 900 });
try {
  const page = await browser.newPage();
  await page.goto(pathToFileURL(resolve(input)).href, { waitUntil: "load", timeout: 120000 });
  if (/^\d+:\d+$/.test(full)) {
    const [y, h] = full.split(":").map(Number);
    await page.screenshot({ path: output, clip: { x: 0, y, width: Number(width), height: h } });
  } else {
    await page.screenshot({ path: output, fullPage: full === "full" });
  }
} finally {
  await close();
}
