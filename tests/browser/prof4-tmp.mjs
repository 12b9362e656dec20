import { chromium } from 'playwright-core';
import { pathToFileURL } from 'node:url';
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox', '--disable-gpu'] });
const page = await browser.newPage({ viewport: { width: 1300, height: 950 } });
await page.goto(pathToFileURL(process.argv[2]).href);
await page.waitForFunction(() => document.documentElement.classList.contains('ready'));
await page.evaluate((s) => window.scenetree.setState({ structure: s, options: { tree: 'build' } }), process.argv[3] || 'kdtree');
const cdp = await page.context().newCDPSession(page);
await cdp.send('Performance.enable');
const m = async () => Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((x) => [x.name, x.value]));
const a = await m();
const t = await page.evaluate(() => { const st = window.scenetree; const t0 = performance.now(); for (let i = 0; i < 20; i++) { const ray = st.state().ray; st.setState({ ray: { ...ray, origin: [ray.origin[0] + 0.01, ray.origin[1]] } }); document.getElementById('frame').getBoundingClientRect(); } return (performance.now() - t0) / 20; });
const b = await m();
console.log('per change ms', t.toFixed(1));
for (const k of ['ScriptDuration', 'RecalcStyleDuration', 'LayoutDuration', 'TaskDuration', 'RecalcStyleCount', 'LayoutCount', 'Nodes'])
  console.log(k, ((b[k] - a[k]) * (k.endsWith('Duration') ? 1000 / 20 : 1 / 20)).toFixed(2));
await browser.close();
