// Debian's chromium, headless, driven by puppeteer-core (pinned in package-lock.json): for
// the pictures of the assembly sheet and the viewer's browser test. Nothing is downloaded:
// puppeteer-core drives the browser that is installed (CHROMIUM, else /usr/bin/chromium).
import { existsSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

// Resolves to { browser, close } or throws an Error whose message says why chromium cannot start.
export async function launchChromium({ width = 1280, height = 800 } = {}) {
  const chromium = process.env.CHROMIUM || "/usr/bin/chromium";
  if (!existsSync(chromium))
    throw new Error(`${chromium} is not installed (Debian package chromium; scripts/bootstrap.sh installs it)`);
  let puppeteer;
  try {
    puppeteer = (await import("puppeteer-core")).default;
  } catch (e) {
    throw new Error(`puppeteer-core is not installed (npm ci, from package-lock.json): ${e.message}`);
  }
  const profile = mkdtempSync(join(tmpdir(), "sherd-chromium-"));
  try {
    const browser = await puppeteer.launch({
      executablePath: chromium,
      headless: true,
      userDataDir: profile,
      defaultViewport: { width, height },
      args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--mute-audio"],
      timeout: 60000,
    });
    return { browser, close: async () => { await browser.close(); rmSync(profile, { recursive: true, force: true }); } };
  } catch (e) {
    rmSync(profile, { recursive: true, force: true });
    throw new Error(`chromium cannot start here: ${String(e.message).split("\n")[0]}`);
  }
}
