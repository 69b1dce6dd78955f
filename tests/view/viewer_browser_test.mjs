// Browser test of viewer.html (issue 8): headless Chromium (Debian's package) opens the page from
// disk (file://), steps through it with the buttons and the keyboard, and checks the number of
// configurations and that the 3-D view is not blank.
//   node viewer_browser_test.mjs --html viewer.html --node-modules DIR --configurations N
//        [--operations M] [--screenshot out.png] [--chromium /usr/bin/chromium]
// Exit codes: 0 passed, 1 failed, 77 skipped (no Chromium: CTest's SKIP_RETURN_CODE).

import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

function argument(name, fallback) {
  const i = process.argv.indexOf(name);
  return i >= 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
}

const html = path.resolve(argument('--html', ''));
const nodeModules = path.resolve(argument('--node-modules', ''));
const expectedConfigurations = Number(argument('--configurations', 'NaN'));
const expectedOperations = argument('--operations');
const screenshot = argument('--screenshot');
const chromium = argument('--chromium', process.env.HOLDFAST_CHROMIUM || '/usr/bin/chromium');

if (!fs.existsSync(chromium)) {
  console.log(`SKIPPED: no Chromium at ${chromium} (apt-get install chromium, or scripts/install-deps.sh)`);
  process.exit(77);
}
if (!fs.existsSync(html)) {
  console.error(`viewer_browser_test: no page at ${html}`);
  process.exit(1);
}
let playwright;
try {
  playwright = createRequire(path.join(nodeModules, 'x.cjs'))('playwright-core');
} catch (error) {
  console.error(`viewer_browser_test: playwright-core not found under ${nodeModules}: ${error.message}`);
  process.exit(1);
}

let passed = 0;
let failed = 0;
function check(condition, what) {
  if (condition) { passed += 1; console.log(`ok   ${what}`); }
  else { failed += 1; console.log(`FAIL ${what}`); }
}

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'holdfast-chromium-'));
const context = await playwright.chromium.launchPersistentContext(userDataDir, {
  executablePath: chromium,
  headless: true,
  viewport: { width: 1280, height: 800 },
  args: [
    '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    // WebGL without a GPU: SwiftShader (software) through ANGLE
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  ],
});
const started = Date.now();
try {
  const page = context.pages()[0] ?? await context.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  const requests = [];
  page.on('request', (request) => { if (!request.url().startsWith('file:')) requests.push(request.url()); });
  await page.goto(pathToFileURL(html).href);
  await page.waitForFunction(() => window.holdfastViewer !== undefined, null, { timeout: 30000 });
  const info = await page.evaluate(() => ({
    ready: window.holdfastViewer.ready, webgl: window.holdfastViewer.webgl,
    configurations: window.holdfastViewer.configurationCount,
    operations: window.holdfastViewer.operationCount,
    frames: window.holdfastViewer.frameCount,
  }));
  console.log(`page: ${JSON.stringify(info)}`);
  check(info.ready === true, 'viewer ready');
  check(info.webgl === true, 'WebGL context created');
  check(info.configurations === expectedConfigurations,
    `window.holdfastViewer.configurationCount = ${info.configurations}, expected ${expectedConfigurations}`);
  if (expectedOperations !== undefined) {
    check(info.operations === Number(expectedOperations), `operationCount = ${info.operations}, expected ${expectedOperations}`);
  }
  const counter = page.locator('#configuration-counter');
  check(await counter.getAttribute('data-configuration-count') === String(expectedConfigurations),
    'DOM counter data-configuration-count');
  check((await page.locator('#path li').count()) === expectedConfigurations, 'chosen path lists every configuration');

  // Step through with the button, then back with the keyboard.
  const seen = [await counter.getAttribute('data-current')];
  for (let k = 1; k < expectedConfigurations; ++k) {
    await page.click('#next-configuration');
    seen.push(await counter.getAttribute('data-current'));
  }
  check(seen.join(',') === [...Array(expectedConfigurations).keys()].join(','), `next button visits ${seen.join(',')}`);
  await page.click('#next-configuration');  // past the end: stays
  check(await counter.getAttribute('data-current') === String(expectedConfigurations - 1), 'stays at the last configuration');
  await page.keyboard.press('ArrowLeft');
  check(await counter.getAttribute('data-current') === String(Math.max(0, expectedConfigurations - 2)), 'ArrowLeft goes back one');
  await page.keyboard.press('ArrowDown');  // first operation: jumps to its configuration
  const opConfiguration = await page.evaluate(() => window.holdfastViewer.currentConfiguration);
  check(opConfiguration >= 1, `ArrowDown selects operation 1, shown in configuration ${opConfiguration}`);
  check((await page.locator('#operations li').count()) > 0, 'the configuration lists its operations');

  // Play the motion q0 -> q1 for a moment: frames advance.
  await page.evaluate(() => window.holdfastViewer.goToConfiguration(0));
  const before = await page.evaluate(() => window.holdfastViewer.currentFrame);
  await page.keyboard.press(' ');
  await page.waitForTimeout(1200);
  const during = await page.evaluate(() => window.holdfastViewer.currentFrame);
  check(info.frames <= expectedConfigurations || during > before, `playing advances frames (${before} -> ${during})`);
  await page.keyboard.press(' ');  // stop

  // Not blank: pixel variance of the 3-D canvas (read back; preserveDrawingBuffer is on).
  await page.evaluate(() => window.holdfastViewer.goToConfiguration(1));
  const stats = await page.evaluate(() => {
    const source = document.querySelector('#scene canvas');
    if (!source) return null;
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(source, 0, 0);
    const pixels = ctx.getImageData(0, 0, copy.width, copy.height).data;
    let sum = 0, sum2 = 0, n = 0;
    const colours = new Set();
    for (let i = 0; i < pixels.length; i += 4 * 7) {
      const grey = 0.299 * pixels[i] + 0.587 * pixels[i + 1] + 0.114 * pixels[i + 2];
      sum += grey; sum2 += grey * grey; n += 1;
      if (colours.size < 5000) colours.add((pixels[i] << 16) | (pixels[i + 1] << 8) | pixels[i + 2]);
    }
    const mean = sum / n;
    return { width: copy.width, height: copy.height, mean, variance: sum2 / n - mean * mean, colours: colours.size };
  });
  console.log(`canvas: ${JSON.stringify(stats)}`);
  check(stats !== null && stats.width > 100 && stats.height > 100, 'canvas has a size');
  check(stats !== null && stats.variance > 50 && stats.colours > 20,
    `canvas is not blank (variance ${stats && stats.variance.toFixed(1)}, ${stats && stats.colours} colours)`);
  if (screenshot) {
    await page.screenshot({ path: screenshot });
    console.log(`screenshot: ${screenshot}`);
  }
  check(errors.length === 0, `no page errors${errors.length ? ': ' + errors.join('; ') : ''}`);
  check(requests.length === 0, `no network requests${requests.length ? ': ' + requests.join(', ') : ''}`);
} catch (error) {
  failed += 1;
  console.log(`FAIL ${error.stack || error}`);
} finally {
  await context.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}
console.log(`browser test took ${((Date.now() - started) / 1000).toFixed(1)} s`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
