// The scene-graph walkthrough page (`scenetree scenegraph walkthrough`) in a
// real browser: every step's caption and its transform stack, product, state
// and lights as the side panel shows them, against the evaluation trace that
// `scenetree scenegraph eval --trace` writes for the same graph. Run by
// run.sh, which sets SCENETREE_SG_PAGES (a JSON list of {page, trace, lang}).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const PAGES = process.env.SCENETREE_SG_PAGES;
if (!PAGES) throw new Error('run me through tests/browser/run.sh');
const pages = JSON.parse(PAGES);

let browser;
before(async () => {
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
});
after(async () => { await browser?.close(); });

async function open(file) {
  const context = await browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  const problems = [];
  const requests = [];
  page.on('console', (message) => {
    if (message.type() === 'error' || message.type() === 'warning') problems.push(`${message.type()}: ${message.text()}`);
  });
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  page.on('request', (request) => requests.push(request.url()));
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => document.documentElement.classList.contains('js'));
  return { context, page, problems, requests };
}

// What the panel writes, computed from the trace file alone.
const number = (x, lang) => (lang === 'cs' ? x.toFixed(2).replace('.', ',') : x.toFixed(2));
const words = {
  en: { identity: 'empty: the identity I', product: 'product', none: 'none', default: 'the default appearance' },
  cs: { identity: 'prázdný: identita I', product: 'složení', none: 'žádná', default: 'výchozí vzhled' },
};

for (const { page: file, trace: traceFile, lang, name } of pages) {
  test(`scene-graph walkthrough, every step as text: ${name}`, async () => {
    const trace = JSON.parse(readFileSync(traceFile, 'utf8'));
    assert.ok(trace.steps.length > 5, 'a walkthrough of several steps');
    const { context, page, problems, requests } = await open(file);
    assert.equal(await page.locator('html').getAttribute('lang'), lang);
    assert.deepEqual(requests.filter((url) => !url.startsWith('file:') && !url.startsWith('data:')), []);
    assert.equal(await page.locator('.frame').count(), trace.steps.length);
    const w = words[lang];
    let sawStack = false;
    let sawLight = false;
    let sawState = false;
    for (let i = 0; i < trace.steps.length; ++i) {
      const step = trace.steps[i];
      if (i > 0) await page.keyboard.press('ArrowRight');
      assert.equal(await page.locator('#counter').textContent(), `${i + 1} / ${trace.steps.length}`);
      assert.equal(await page.locator('.frame.current').getAttribute('data-step'), String(i + 1));
      assert.equal(await page.locator('#caption').textContent(), step.caption[lang], `caption of step ${i + 1}`);

      // The transform stack bottom first, top last, each entry with its matrix.
      const transforms = step.transforms || [];
      const expected = transforms.map((entry) => `${entry.id} [${entry.matrix.map((x) => number(x, lang)).join(' ')}]`);
      const items = page.locator('#facts .fact-stack ol.stack-list li');
      const shown = await items.evaluateAll((lis) => lis.map((li) => li.firstChild.textContent));
      assert.deepEqual(shown, expected, `transform stack of step ${i + 1}`);
      if (expected.length > 0) {
        sawStack = true;
      } else {
        assert.equal(await page.locator('#facts .fact-stack dd .muted').textContent(), w.identity);
      }
      assert.equal(await page.locator('#facts .fact-stack .pushed').textContent(),
        `${w.product}: ${step.product || 'I'}`, `product of step ${i + 1}`);

      // The appearance in force and the lights.
      const look = (step.state && step.state.appearance) || {};
      const keys = Object.keys(look);
      if (keys.length > 0) sawState = true;
      assert.equal(await page.locator('#facts .fact-state dd span').textContent(),
        keys.length ? keys.map((k) => `${k} ${look[k]}`).join(', ') : w.default, `state of step ${i + 1}`);
      const lights = step.lights || [];
      if (lights.length > 0) sawLight = true;
      assert.equal(await page.locator('#facts .fact-lights dd span').textContent(),
        lights.length ? lights.join(', ') : w.none, `lights of step ${i + 1}`);
    }
    // The graphs under test exercise every part of the panel.
    assert.ok(sawStack, 'some step has a transform on the stack');
    assert.ok(sawState || sawLight, 'some step has an appearance or a light in force');
    // End, then Home: the first step again.
    await page.keyboard.press('End');
    assert.equal(await page.locator('#counter').textContent(), `${trace.steps.length} / ${trace.steps.length}`);
    await page.keyboard.press('Home');
    assert.equal(await page.locator('#counter').textContent(), `1 / ${trace.steps.length}`);
    assert.deepEqual(problems, []);
    await context.close();
  });
}
