// Browser test of the viewer in headless Chromium (Debian's /usr/bin/chromium through
// playwright-core): the page loads and connects, shows a non-blank frame, the plots update,
// and pressing "pick up" in the carry scene gets an accepted reply. Saves a screenshot.
//
// usage: node viewer.test.mjs --screenshot FILE [--corniche-server BIN] --server BIN --web-root DIR
// (corniche-server --scene carry when given and built, else the synthetic test server).
// Exit code 77 means "skipped" (no Chromium or no playwright-core installed).
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, existsSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith('--') ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
const CHROMIUM = process.env.CORNICHE_CHROMIUM || '/usr/bin/chromium';

function skip(why) { console.log(`SKIP: ${why}`); process.exit(77); }
function fail(why) { throw new Error(why); }

if (!existsSync(CHROMIUM)) skip(`no ${CHROMIUM}`);
let chromium;
try { ({ chromium } = await import('playwright-core')); } catch { skip('playwright-core not installed (npm ci --prefix tests/web)'); }

function freePort() {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => { const { port } = s.address(); s.close(() => resolve(port)); });
  });
}

async function startServer() {
  const port = await freePort();
  let cmd, argv;
  if (args['corniche-server'] && !existsSync(args['corniche-server'])) {
    console.log(`note: ${args['corniche-server']} not built; using the synthetic test server`);
    delete args['corniche-server'];
  }
  if (args['corniche-server']) {
    cmd = args['corniche-server'];
    // The whole-body controller on `carry`, on the stepped clock: nothing moves until the page
    // asks (the scene's sequence grasps the box 3.4 s in, so the pickup is pressed before).
    argv = ['--scene', 'carry', '--controller', 'wholebody', '--clock', 'stepped',
      '--http', String(port), '--bind', '127.0.0.1', '--domain', String(100 + (process.pid % 100))];
  } else {
    cmd = args.server;
    argv = ['--web-root', args['web-root'], '--port', String(port)];
  }
  const child = spawn(cmd, argv, { stdio: ['pipe', 'pipe', 'pipe'], env: { ...process.env,
    CYCLONEDDS_URI: '<General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>' } });
  let log = '';
  child.on('error', (e) => { log += `spawn failed: ${e.message}\n`; });
  child.stdout.on('data', (d) => { log += d; });
  child.stderr.on('data', (d) => { log += d; });
  // Ready when the port accepts connections (the whole-body controller's setup takes a while).
  const deadline = Date.now() + 90000;
  for (;;) {
    if (child.exitCode !== null) fail(`server exited (${child.exitCode}):\n${log}`);
    const ok = await fetch(`http://127.0.0.1:${port}/`).then((r) => r.ok).catch(() => false);
    if (ok) break;
    if (Date.now() > deadline) fail(`server not ready on ${port}:\n${log}`);
    await new Promise((r) => setTimeout(r, 200));
  }
  return { child, port, log: () => log };
}

async function waitFor(page, fn, arg, what, timeout = 20000) {
  try { await page.waitForFunction(fn, arg, { timeout, polling: 100 }); } catch { fail(`timed out waiting for ${what}`); }
}

const server = await startServer();
const realServer = Boolean(args['corniche-server']);
const profile = mkdtempSync(join(tmpdir(), 'corniche-chromium-'));
let browser;
let status = 0;
try {
  // A fresh profile directory (playwright passes it as --user-data-dir).
  browser = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1280, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = browser.pages()[0] || await browser.newPage();
  const consoleErrors = [];
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  await page.goto(`http://127.0.0.1:${server.port}/`);

  await waitFor(page, () => document.getElementById('connection').textContent === 'connected', null, 'connection');
  console.log('connected');

  // The scene is "carry": press pick up and expect exactly one reply, accepted by the real
  // server's whole-body controller (and by the synthetic one).
  await waitFor(page, () => (window.corniche.stats.states > 0), null, 'a state');
  const scene = await page.evaluate(() => document.getElementById('simstatus').textContent);
  if (!scene.startsWith('carry')) fail(`not the carry scene: ${scene}`);
  await waitFor(page, () => document.getElementById('object').value !== '', null, 'the object name');
  await page.click('#pickup');
  await waitFor(page, () => window.corniche.stats.lastReply !== null, null, 'a reply to pickup', 30000);
  const reply = await page.evaluate(() => window.corniche.stats.lastReply);
  console.log('pickup reply', JSON.stringify(reply));
  const shown = await page.textContent('#reply');
  if (!reply.accepted) fail(`pickup rejected: ${reply.code} ${reply.message}`);
  if (!shown.includes('accepted')) fail(`reply not shown: ${shown}`);
  let plotsBefore = null;
  if (realServer) {
    // Run 6 s of simulation with the step button (the scene's sequence grasps the box at 3.4 s);
    // the frames and plots below must have followed that motion.
    plotsBefore = await page.evaluate(() => window.corniche.stats.plotUpdates || 0);
    await page.evaluate(() => { window.corniche.stats.lastReply = null; });
    await page.fill('#step-count', '6000');
    await page.click('#step');
    await waitFor(page, () => window.corniche.stats.lastReply !== null, null, 'a reply to step', 30000);
    const stepped = await page.evaluate(() => window.corniche.stats.lastReply);
    if (!stepped.accepted) fail(`step rejected: ${stepped.code} ${stepped.message}`);
    // The page shows what the server holds: the box, grasped at 3.4 s by the scene's sequence.
    await waitFor(page, () => {
      const st = document.getElementById('simstatus').textContent;
      const t = Number((/t = ([0-9.]+) s/.exec(st) || [])[1]);
      return st.includes('paused') && t >= 5.9;
    }, null, 'the 6000 steps run', 120000);
    const held = (await page.textContent('#held')) || 'holding nothing';
    console.log('after the steps:', await page.textContent('#simstatus'), '|', held);
    if (!held.includes('holding box')) fail(`after 6 s the page shows '${held}', not the box held`);
  }

  // A non-blank frame: at least two frames shown, and the image is not a single colour.
  await waitFor(page, () => window.corniche.stats.frames >= 2, null, 'two frames');
  // The <img> swaps to a new frame about 30 times a second; sample it between two swaps.
  const sample = () => page.evaluate(() => {
    const img = document.getElementById('frame');
    if (!img.complete || img.naturalWidth === 0) return null;
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    let lo = 255, hi = 0;
    for (let i = 0; i < d.length; i += 4 * 97) {
      const y = (d[i] + d[i + 1] + d[i + 2]) / 3;
      lo = Math.min(lo, y); hi = Math.max(hi, y);
      colours.add((d[i] >> 4) * 256 + (d[i + 1] >> 4) * 16 + (d[i + 2] >> 4));
    }
    return { w: c.width, h: c.height, range: hi - lo, colours: colours.size };
  });
  let spread = null;
  for (let i = 0; i < 50 && !spread; i++) {
    spread = await sample().catch(() => null);
    if (!spread) await page.waitForTimeout(20);
  }
  if (!spread) fail('could not sample the frame image');
  console.log('frame', spread);
  if (spread.w < 16 || spread.range < 40 || spread.colours < 8) fail(`blank frame: ${JSON.stringify(spread)}`);

  // The plots update: counters move and the CoM plot has drawn pixels.
  const before = plotsBefore ?? await page.evaluate(() => window.corniche.stats.plotUpdates || 0);
  await waitFor(page, (b) => (window.corniche.stats.plotUpdates || 0) > b + 10, before, 'plot updates');
  const after = await page.evaluate(() => window.corniche.stats.plotUpdates || 0);
  const inked = await page.evaluate(() => {
    const c = document.getElementById('plot-com-y');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let red = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] > 150 && d[i + 1] < 100 && d[i + 3] > 0) red++;
    return red;
  });
  if (inked < 20) fail(`CoM plot shows no measured curve (${inked} red pixels)`);
  console.log(`plots: ${before} -> ${after} updates, ${inked} measured-curve pixels`);

  // Pause goes through the same command path and is accepted by every server.
  await page.evaluate(() => { window.corniche.stats.lastReply = null; });
  await page.click('#pause');
  await waitFor(page, () => window.corniche.stats.lastReply !== null, null, 'a reply to pause', 30000);
  const paused = await page.evaluate(() => window.corniche.stats.lastReply);
  console.log('pause reply', JSON.stringify(paused));
  if (!paused.accepted) fail(`pause rejected: ${paused.code} ${paused.message}`);

  if (args.screenshot) await page.screenshot({ path: args.screenshot, fullPage: true });
  if (consoleErrors.length) fail(`page errors: ${consoleErrors.join('; ')}`);
  console.log(`PASS (screenshot ${args.screenshot || 'not saved'})`);
} catch (e) {
  console.error(`FAIL: ${e.message}\n--- server log ---\n${server.log()}`);
  status = 1;
} finally {
  if (browser) await browser.close();
  server.child.stdin.end();
  server.child.kill('SIGTERM');
  rmSync(profile, { recursive: true, force: true });
}
process.exit(status);
