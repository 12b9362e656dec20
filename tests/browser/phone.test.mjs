// The walkthrough player on a phone held upright (390 × 844, touch): the
// picture as wide as the screen, the caption and the panels below it, the
// controls within the thumb's reach and large enough for it, nothing to
// scroll sideways, and the picture enlarged by a tap or a pinch. Both pages:
// the ray traversal (`scenetree demo`, `walkthrough`) and the scene graph's
// evaluation (`scenetree scenegraph walkthrough`). Run by run.sh, which sets
// SCENETREE_DEMO_DIR, SCENETREE_EXACT_DIR, SCENETREE_SG_PAGES and
// SCENETREE_SCREENSHOT (the phone's screenshots go beside that one).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const DEMO = process.env.SCENETREE_DEMO_DIR;
const EXACT = process.env.SCENETREE_EXACT_DIR;
const SG_PAGES = process.env.SCENETREE_SG_PAGES;
const SCREENSHOT = process.env.SCENETREE_SCREENSHOT;
if (!DEMO || !EXACT || !SG_PAGES || !SCREENSHOT) throw new Error('run me through tests/browser/run.sh');

const PHONE = { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true };
const TARGET = 44;  // the smallest touch target, in CSS px (WCAG 2.5.5, Apple, Material)

const walkthroughs = [
  { name: 'KD1, the demo, English', url: pathToFileURL(join(DEMO, 'index.html')).href,
    trace: JSON.parse(readFileSync(join(DEMO, 'trace.json'), 'utf8')), lang: 'en' },
  { name: 'KD1 exact with the mailbox, Czech', url: pathToFileURL(join(EXACT, 'index.html')).href,
    trace: JSON.parse(readFileSync(join(EXACT, 'trace.json'), 'utf8')), lang: 'cs' },
  ...JSON.parse(SG_PAGES).map(({ name, page, trace, lang }) => ({
    name: `scene graph ${name}`, url: pathToFileURL(page).href, trace: JSON.parse(readFileSync(trace, 'utf8')), lang,
  })),
];
const demo = walkthroughs[0];
const sceneGraph = walkthroughs.find((w) => w.name.startsWith('scene graph'));

let browser;
before(async () => {
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
});
after(async () => { await browser?.close(); });

async function open(url, options = PHONE) {
  const context = await browser.newContext(options);
  const page = await context.newPage();
  const problems = [];
  page.on('console', (message) => {
    if (message.type() === 'error' || message.type() === 'warning') problems.push(`${message.type()}: ${message.text()}`);
  });
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  await page.goto(url);
  await page.waitForFunction(() => document.documentElement.classList.contains('js'));
  return { context, page, problems };
}

// The current frame's picture in the page's language, its box on the screen.
const picture = (page) => page.evaluate(() => {
  const svg = document.querySelector(`.frame.current .frame-svg[data-lang="${document.documentElement.lang}"]`);
  const { x, y, width, height } = svg.getBoundingClientRect();
  return { x, y, width, height };
});
const box = (page, selector) => page.locator(selector).evaluate((node) => {
  const { x, y, width, height, bottom } = node.getBoundingClientRect();
  return { x, y, width, height, bottom };
});
const pageWidth = (page) => page.evaluate(() => document.scrollingElement.scrollWidth);
const counter = (page) => page.locator('#counter').textContent();
const zoomed = (page) => page.locator('#frames').evaluate((frames) => frames.classList.contains('zoomed'));
const shown = (text) => text.replace(/P_([A-Za-z0-9]+)/g, 'P$1');

// Every control that can be seen, with its size when it is too small to tap.
const smallTargets = (page, least) => page.evaluate((least) => Array.from(
  document.querySelectorAll('a[href], button, input, select, summary, [tabindex]:not([tabindex="-1"])'))
  .filter((node) => node.getClientRects().length > 0 && getComputedStyle(node).visibility !== 'hidden')
  .map((node) => ({ node, rect: node.getBoundingClientRect() }))
  .filter(({ rect }) => rect.width < least || rect.height < least)
  .map(({ node, rect }) => `${node.id || node.className || node.tagName}: ${rect.width.toFixed(1)} × ${rect.height.toFixed(1)}`), least);

// Fingers on the touchscreen: each moves from its first point to its second.
async function fingers(page, paths, steps = 8) {
  const cdp = await page.context().newCDPSession(page);
  const at = (t) => paths.map(([[x0, y0], [x1, y1]], id) => ({ x: x0 + (x1 - x0) * t, y: y0 + (y1 - y0) * t, id }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
  for (let k = 1; k <= steps; ++k) await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(k / steps) });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

for (const { name, url, trace, lang } of walkthroughs) {
  test(`phone: the picture spans the screen, the text below it, thumb-sized controls: ${name}`, async () => {
    const { context, page, problems } = await open(url);
    const total = trace.steps.length;
    const shot = await picture(page);
    assert.ok(shot.width >= 360, `the picture is ${shot.width} px wide`);
    assert.ok(shot.x >= 0 && shot.x + shot.width <= 390, 'the whole picture is on the screen');
    // The caption and the panels come under the picture.
    const panel = await box(page, '#panel');
    assert.ok(panel.y >= shot.y + shot.height, 'the panel is below the picture');
    assert.ok(panel.width >= 360, `the panel is ${panel.width} px wide`);
    // The controls stay at the bottom of the screen, also in the middle of the page.
    assert.ok(Math.abs((await box(page, '#controls')).bottom - 844) <= 1, 'the controls at the bottom of the screen');
    await page.evaluate(() => window.scrollTo(0, document.scrollingElement.scrollHeight / 2));
    assert.ok(Math.abs((await box(page, '#controls')).bottom - 844) <= 1, 'the controls at the bottom, scrolled');
    await page.evaluate(() => window.scrollTo(0, 0));
    assert.deepEqual(await smallTargets(page, TARGET), []);

    // Every step by tapping Forward, with every field of the step open:
    // the right caption, and nothing wider than the screen.
    await page.locator('#details summary').tap();
    for (let i = 0; i < total; ++i) {
      if (i > 0) await page.locator('#forward').tap();
      assert.equal(await counter(page), `${i + 1} / ${total}`);
      assert.equal(await page.locator('.frame.current').getAttribute('data-step'), String(i + 1));
      assert.equal(await page.locator('#caption').textContent(), shown(trace.steps[i].caption[lang]), `caption of step ${i + 1}`);
      const width = await pageWidth(page);
      assert.ok(width <= 390, `step ${i + 1}: the page is ${width} px wide`);
    }
    assert.deepEqual(await smallTargets(page, TARGET), []);
    await page.locator('#first').tap();
    assert.equal(await counter(page), `1 / ${total}`);
    await page.locator('#last').tap();
    assert.equal(await counter(page), `${total} / ${total}`);
    await page.locator('#back').tap();
    assert.equal(await counter(page), `${total - 1} / ${total}`);
    // The list of all steps: a tap on one goes there.
    await page.locator('#step-list .step-link[data-step="2"]').tap();
    assert.equal(await counter(page), `2 / ${total}`);
    assert.deepEqual(problems, []);
    await context.close();
  });
}

test('phone: a tap enlarges the picture, a second tap closes it; so do Escape and the back gesture', async () => {
  const { context, page, problems } = await open(`${demo.url}#step=3`);
  const small = await picture(page);
  // A tap on the middle of the picture: the whole screen, at the size the
  // frame was drawn for (1024 px), the tapped point still under the finger.
  const finger = { x: small.x + small.width / 2, y: small.y + small.height * 0.4 };
  await page.touchscreen.tap(finger.x, finger.y);
  assert.equal(await zoomed(page), true);
  assert.deepEqual(await box(page, '#frames').then(({ x, y, width, height }) => [x, y, width, height]), [0, 0, 390, 844]);
  assert.equal(await page.locator('#frames').getAttribute('role'), 'dialog');
  const big = await picture(page);
  assert.ok(big.width >= 1000, `enlarged to ${big.width} px`);
  assert.ok(Math.abs((finger.x - big.x) / big.width - 0.5) < 0.01, 'the tapped point stays under the finger');
  assert.ok(await pageWidth(page) <= 390, 'the page itself does not widen');
  assert.deepEqual(await smallTargets(page, TARGET), []);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'unzoom');

  // A drag moves the picture and does not close it; a pinch zooms it.
  const before = await picture(page);
  await fingers(page, [[[300, 420], [200, 420]]]);
  assert.equal(await zoomed(page), true, 'a drag is no tap');
  const dragged = await picture(page);
  assert.ok(Math.abs(dragged.x - (before.x - 100)) <= 2, `dragged from ${before.x} to ${dragged.x}`);
  await fingers(page, [[[160, 420], [100, 420]], [[230, 420], [290, 420]]]);
  assert.equal(await zoomed(page), true, 'a pinch is no tap');
  const pinched = await picture(page);
  assert.ok(Math.abs(pinched.width / big.width - 190 / 70) < 0.05, `pinched from ${big.width} to ${pinched.width} px`);

  // The second tap: back to the page, at the same step and address.
  await page.touchscreen.tap(200, 300);
  assert.equal(await zoomed(page), false);
  assert.ok((await picture(page)).width >= 360);
  assert.equal(await counter(page), `3 / ${demo.trace.steps.length}`);
  await page.waitForFunction(() => !(history.state && history.state.scenetreeZoom));
  assert.equal(new URL(page.url()).hash, '#step=3');

  // The enlarge button, then Escape: the focus goes back to the button.
  await page.locator('#enlarge').tap();
  assert.equal(await zoomed(page), true);
  const opened = await picture(page);
  await page.keyboard.press('+');
  assert.ok(Math.abs((await picture(page)).width / opened.width - 1.25) < 0.01, '+ zooms in');
  await page.keyboard.press('Escape');
  assert.equal(await zoomed(page), false);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'enlarge');
  await page.waitForFunction(() => !(history.state && history.state.scenetreeZoom));

  // The close button; then the back gesture, after a step taken while enlarged.
  await page.locator('#enlarge').tap();
  await page.locator('#unzoom').tap();
  assert.equal(await zoomed(page), false);
  await page.waitForFunction(() => !(history.state && history.state.scenetreeZoom));
  await page.locator('#enlarge').tap();
  await page.keyboard.press('ArrowRight');
  assert.equal(await counter(page), `4 / ${demo.trace.steps.length}`);
  await page.goBack();
  await page.waitForFunction(() => !document.getElementById('frames').classList.contains('zoomed'));
  assert.equal(await counter(page), `4 / ${demo.trace.steps.length}`);
  assert.equal(new URL(page.url()).hash, '#step=4');
  assert.deepEqual(problems, []);
  await context.close();
});

test(`phone: pinching the small picture enlarges it: ${sceneGraph.name}`, async () => {
  const { context, page, problems } = await open(`${sceneGraph.url}#step=5`);
  const small = await picture(page);
  const y = small.y + small.height / 2;
  await fingers(page, [[[170, y], [110, y]], [[220, y], [280, y]]]);
  assert.equal(await zoomed(page), true);
  const big = await picture(page);
  assert.ok(big.width > 2 * small.width, `pinched from ${small.width} to ${big.width} px`);
  await page.touchscreen.tap(200, 200);
  assert.equal(await zoomed(page), false);
  assert.equal(await counter(page), `5 / ${sceneGraph.trace.steps.length}`);
  assert.deepEqual(problems, []);
  await context.close();
});

test('a small phone (320 × 640): the controls still fit, side by side, and nothing scrolls sideways', async () => {
  const { context, page, problems } = await open(walkthroughs[1].url, { ...PHONE, viewport: { width: 320, height: 640 } });
  assert.ok(await pageWidth(page) <= 320);
  assert.ok((await picture(page)).width >= 300);
  const boxes = await page.locator('#controls button, #speed, #timeline').evaluateAll((nodes) => nodes.map((node) => {
    const { left, right, top, bottom } = node.getBoundingClientRect();
    return { id: node.id, left, right, top, bottom };
  }));
  for (const a of boxes) {
    assert.ok(a.left >= 0 && a.right <= 320, `${a.id} on the screen`);
    for (const b of boxes) {
      const apart = a.right <= b.left || b.right <= a.left || a.bottom <= b.top || b.bottom <= a.top;
      assert.ok(a === b || apart, `${a.id} and ${b.id} do not overlap`);
    }
  }
  assert.deepEqual(await smallTargets(page, TARGET), []);
  assert.deepEqual(problems, []);
  await context.close();
});

test('desktop (1280 × 800): the layout of wide screens stays as it was', async () => {
  const { context, page, problems } = await open(`${demo.url}#step=3`, { viewport: { width: 1280, height: 800 } });
  // The controls at the top, with their words; the text beside the picture.
  const controls = await box(page, '#controls');
  const frames = await box(page, '#frames');
  const panel = await box(page, '#panel');
  assert.ok(controls.y < frames.y, 'the controls above the picture');
  assert.ok(panel.x >= frames.x + frames.width, 'the panel beside the picture');
  assert.ok((await box(page, '#forward span')).width > 20, 'the buttons have their words');
  assert.equal(await page.locator('#speed option:checked').textContent(), 'normal (2 s a step)');
  for (const id of ['#enlarge', '#unzoom']) assert.equal(await page.locator(id).isVisible(), false, `${id} hidden`);
  // A click on the picture enlarges nothing.
  await page.locator('.frame.current .frame-svg[data-lang="en"]').click();
  assert.equal(await zoomed(page), false);
  assert.deepEqual(problems, []);
  await context.close();
});

test('screenshots of the phone layout (for the docs) are not blank', async () => {
  const { context, page, problems } = await open(`${demo.url}#step=6`, { ...PHONE, deviceScaleFactor: 2 });
  const folder = dirname(SCREENSHOT);
  const paths = [join(folder, 'player-phone.png'), join(folder, 'player-phone-enlarged.png')];
  await page.screenshot({ path: paths[0] });
  const small = await picture(page);
  await page.touchscreen.tap(small.x + small.width * 0.75, small.y + small.height * 0.4);
  assert.equal(await zoomed(page), true);
  await page.screenshot({ path: paths[1] });
  for (const path of paths) {
    const size = readFileSync(path).readUInt32BE(16);  // the PNG's width, from its header
    assert.equal(size, 780, `${path}: 390 px at 2 pixels a px`);
    assert.ok(readFileSync(path).length > 20000, `${path} is a picture`);
  }
  assert.deepEqual(problems, []);
  await context.close();
});
