// Copyright 2026 wing_model developers
// SPDX-License-Identifier: Apache-2.0

// Open the Rerun web viewer in headless Chromium (Debian's /usr/bin/chromium, SwiftShader rendering),
// save a screenshot every 2 s (printing "SHOT <path>") for the caller to inspect.
// Usage: node screenshot.mjs URL OUT.png [TIMEOUT_S]   (never downloads a browser)
import { chromium } from "playwright-core";
import { mkdtempSync, renameSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

const [url, out, timeoutArg] = process.argv.slice(2);
const timeoutMs = 1000 * Number(timeoutArg || 120);
const userDataDir = mkdtempSync(join(tmpdir(), "wing-model-chromium-"));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1400, height: 900 },
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
});
const page = context.pages()[0] ?? (await context.newPage());
await page.goto(url, { waitUntil: "load", timeout: timeoutMs });
// The viewer draws into a canvas (egui): the caller decides from the pixels whether the recording is
// shown. Take a screenshot every 2 s and print "SHOT <path>" until the timeout or until killed.
await page.waitForSelector("canvas", { timeout: timeoutMs });
const deadline = Date.now() + timeoutMs;
// A busy page (a large recording being ingested, a loaded machine) may not answer a screenshot for a
// while: each attempt waits up to the time left; a failed one prints "BUSY <message>" and retries.
while (Date.now() < deadline) {
  await page.waitForTimeout(2000);
  try {
    await page.screenshot({ path: `${out}.tmp.png`, timeout: Math.max(1000, deadline - Date.now()) });
  } catch (err) {
    console.log(`BUSY ${String(err.message).split("\n")[0]}`);
    continue;
  }
  renameSync(`${out}.tmp.png`, out); // the reader never sees half a file
  console.log(`SHOT ${out}`);
}
await context.close();
