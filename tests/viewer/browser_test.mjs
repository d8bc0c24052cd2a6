// viewer.html in a real browser: Debian's chromium, headless, driven by puppeteer-core.
//   node browser_test.mjs OUT/viewer.html SHOT_DIR
// Exit 0 when every check passes, 1 when one fails, 77 (ctest's skip) when chromium cannot start.
import { existsSync, mkdirSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { launchChromium } from "../../scripts/chromium.mjs";

const [page_path, shots = join(tmpdir(), `sherd-viewer-shots-${process.pid}`)] = process.argv.slice(2);
if (!page_path || !existsSync(page_path)) {
  console.error(`browser_test: no viewer.html at ${page_path}: build the puzzle first`);
  process.exit(1);
}
const SKIP = 77;
let chrome;
try {
  chrome = await launchChromium();
} catch (e) {
  console.log(`SKIP: ${e.message}`);
  process.exit(SKIP);
}
const browser = chrome.browser;
mkdirSync(shots, { recursive: true });

let passed = 0, failed = 0;
function check(name, ok, detail = "") {
  if (ok) ++passed; else ++failed;
  console.log(`${ok ? "ok  " : "FAIL"} ${name}${detail ? ": " + detail : ""}`);
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

try {
  const page = await browser.newPage();
  const errors = [];
  const requests = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) requests.push(r.url()); });
  const url = pathToFileURL(resolve(page_path)).href;
  const t0 = Date.now();
  await page.goto(url, { waitUntil: "load", timeout: 120000 });
  await page.waitForFunction(() => document.body.dataset.ready === "1", { timeout: 120000 }).catch(() => {});
  const loadMs = Date.now() - t0;
  const ready = await page.evaluate(() => document.body.dataset.ready === "1");
  check("the page loads from file:// and starts", ready, `${loadMs} ms to ready`);
  if (!ready) throw new Error(`viewer did not start: ${errors.join(" | ")}`);
  await sleep(300);
  const facts = await page.evaluate(() => ({ triangles: sherd.triangles, parts: sherd.parts.length, script_ms: sherd.scriptMs, ready_ms: sherd.readyMs }));
  console.log(`info: ${facts.parts} parts, ${facts.triangles} triangles; ready ${facts.ready_ms.toFixed(0)} ms after opening ` +
              `(the viewer's own script ${facts.script_ms.toFixed(0)} ms), load event ${loadMs} ms`);
  check("no console error", errors.length === 0, errors.join(" | "));
  check("no request leaves the machine", requests.length === 0, requests.join(" "));

  // The canvas is not blank: the spread of its pixels' brightness, and how much differs from the background.
  const stats = () => page.evaluate(() => {
    const c = document.querySelector("#app canvas");
    const w = 320, h = Math.round((320 * c.height) / c.width);
    const t = document.createElement("canvas");
    t.width = w; t.height = h;
    const ctx = t.getContext("2d");
    ctx.drawImage(c, 0, 0, w, h);
    const d = ctx.getImageData(0, 0, w, h).data;
    const bg = [d[0], d[1], d[2]];
    let sum = 0, sum2 = 0, differ = 0;
    for (let i = 0; i < d.length; i += 4) {
      const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      sum += y; sum2 += y * y;
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) ++differ;
    }
    const n = d.length / 4, mean = sum / n;
    return { sd: Math.sqrt(Math.max(0, sum2 / n - mean * mean)), drawn: differ / n };
  });
  const s = await stats();
  await page.screenshot({ path: join(shots, "viewer.png") });
  check("the canvas is not blank", s.sd > 8 && s.drawn > 0.05,
        `brightness sd ${s.sd.toFixed(1)}, ${(100 * s.drawn).toFixed(0)} % of pixels drawn`);

  // Click piece 3 (turned to face the camera): its number shows.
  await page.evaluate(() => sherd.lookAt("03"));
  await sleep(200);
  const p3 = await page.evaluate(() => sherd.grabPoint("03"));
  if (p3) await page.mouse.click(p3.x, p3.y);
  await sleep(200);
  const shown = await page.evaluate(() => { const n = document.getElementById("info-number"); return n && !document.getElementById("info").hidden ? n.textContent : ""; });
  check('clicking piece 3 shows "03"', shown === "03", `shows "${shown}"`);
  await page.screenshot({ path: join(shots, "viewer-piece-03.png") });

  // The exploded view.
  await page.click("#assembled");
  await page.$eval("#explode", (e) => { e.value = 100; e.dispatchEvent(new Event("input")); });
  await sleep(200);
  await page.screenshot({ path: join(shots, "viewer-exploded.png") });
  await page.$eval("#explode", (e) => { e.value = 0; e.dispatchEvent(new Event("input")); });

  // Play: drag a loose piece to its place; it snaps, and the counter goes up.
  await page.click("#play");
  await sleep(300);
  await page.screenshot({ path: join(shots, "viewer-play.png") });
  const start = await page.evaluate(() => ({ ...sherd.state(), loose: sherd.parts.filter((p) => p.kind === "piece" && !p.base).map((p) => p.number) }));
  const counterText = () => page.$eval("#counter", (e) => e.textContent);
  check("play starts with the base pieces in place", start.playing && start.placed === start.total - start.loose.length,
        `${await counterText()}`);
  async function dragTo(number, target) {
    const g = await page.evaluate((n) => sherd.grabPoint(n), number);
    if (!g) return false;
    const now = await page.evaluate((n) => sherd.centroid(n), number);
    const to = { x: g.x + target.x - now.x, y: g.y + target.y - now.y };
    await page.mouse.move(g.x, g.y);
    await page.mouse.down();
    for (let k = 1; k <= 12; ++k) await page.mouse.move(g.x + ((to.x - g.x) * k) / 12, g.y + ((to.y - g.y) * k) / 12);
    await page.mouse.up();
    await sleep(100);
    return true;
  }
  if (start.loose.length < 2) {
    check("the puzzle has two loose pieces to play with", false, `${start.loose.length}`);
  } else {
    const a = start.loose[0];
    const home = await page.evaluate((n) => sherd.centroid(n, "home"), a);
    const grabbed = await dragTo(a, home);
    const after = await page.evaluate(() => sherd.state());
    const snapped = await page.evaluate((n) => sherd.placed(n), a);
    check(`dragging piece ${a} to its place snaps it in`, grabbed && snapped && after.placed === start.placed + 1,
          `${await counterText()}`);
    check("the counter says so", (await counterText()) === `${start.placed + 1} / ${start.total} placed`, await counterText());

    // A wrong place: the home of the piece whose place is farthest on screen from this one's.
    const b = start.loose[1];
    const far = await page.evaluate((n) => {
      const mine = sherd.centroid(n, "home");
      let best = null, d = -1;
      for (const p of sherd.parts) {
        if (p.kind !== "piece" || p.number === n) continue;
        const h = sherd.centroid(p.number, "home");
        const e = Math.hypot(h.x - mine.x, h.y - mine.y);
        if (e > d) d = e, best = { number: p.number, at: h };
      }
      return best;
    }, b);
    await dragTo(b, far.at);
    const wrong = await page.evaluate((n) => sherd.placed(n), b);
    const after2 = await page.evaluate(() => sherd.state());
    check(`dragging piece ${b} to the place of piece ${far.number} does not snap`, !wrong && after2.placed === after.placed,
          `${await counterText()}`);
    await page.screenshot({ path: join(shots, "viewer-play-moves.png") });
  }
  check("no console error after playing", errors.length === 0, errors.join(" | "));

  // The assembly sheet's exploded picture (scripts/viewer-pictures.mjs) shows every part whole.
  await page.evaluate(() => sherd.picture("exploded"));
  await sleep(200);
  const seen = await page.evaluate(() => sherd.outOfView());
  await page.screenshot({ path: join(shots, "picture-exploded.png") });
  check("the exploded picture frames every part", seen.all > 0 && seen.out === 0,
        `${seen.out} of ${seen.all} vertices out of view`);
  writeFileSync(join(shots, "browser.json"), JSON.stringify({ load_ms: loadMs, ...facts, canvas: s }, null, 2));
} catch (e) {
  check("the browser test ran to its end", false, String(e && e.stack || e));
} finally {
  await chrome.close();
}
console.log(`screenshots: ${shots}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
