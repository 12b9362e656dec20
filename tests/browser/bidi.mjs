// A small WebDriver BiDi client for Debian's firefox-esr, headless. The
// playwright-core of package.json drives Firefox over BiDi too, but it sends
// emulation.setMediaFeaturesOverride whenever it opens a context, and the ESR
// does not know that command; so the Firefox tests speak the standard
// protocol themselves: a WebSocket (RFC 6455, over node:http's upgrade, so
// that node 20 needs no flag) and the few commands they use.
import { spawn } from 'node:child_process';
import { randomBytes } from 'node:crypto';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { request } from 'node:http';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export const FIREFOX = '/usr/bin/firefox-esr';

// --- the WebSocket: text frames out (masked, as a client must), frames in ---

function connect(url) {
  return new Promise((resolve, reject) => {
    const key = randomBytes(16).toString('base64');
    const req = request(url.replace(/^ws:/, 'http:'), {
      headers: { Connection: 'Upgrade', Upgrade: 'websocket', 'Sec-WebSocket-Key': key, 'Sec-WebSocket-Version': '13' },
    });
    req.on('upgrade', (_response, socket, head) => resolve(new Socket(socket, head)));
    req.on('response', (response) => reject(new Error(`${url}: HTTP ${response.statusCode}, not a WebSocket`)));
    req.on('error', reject);
    req.end();
  });
}

class Socket {
  constructor(socket, head) {
    this.socket = socket;
    this.buffer = head;
    this.parts = [];
    this.onmessage = () => {};
    this.onclose = () => {};
    socket.on('data', (chunk) => {
      this.buffer = Buffer.concat([this.buffer, chunk]);
      this.read();
    });
    socket.on('close', () => this.onclose());
    socket.on('error', () => {});
  }

  read() {
    for (;;) {
      const b = this.buffer;
      if (b.length < 2) return;
      const fin = (b[0] & 0x80) !== 0;
      const opcode = b[0] & 0x0f;
      let length = b[1] & 0x7f;
      let at = 2;
      if (length === 126) {
        if (b.length < 4) return;
        length = b.readUInt16BE(2);
        at = 4;
      } else if (length === 127) {
        if (b.length < 10) return;
        length = Number(b.readBigUInt64BE(2));
        at = 10;
      }
      if (b.length < at + length) return;
      const payload = b.subarray(at, at + length);
      this.buffer = b.subarray(at + length);
      if (opcode === 0x8) {
        this.socket.end();
        return;
      }
      if (opcode === 0x9) this.frame(0xa, payload);
      if (opcode === 0x1 || opcode === 0x0) {
        this.parts.push(payload);
        if (fin) {
          const text = Buffer.concat(this.parts).toString('utf8');
          this.parts = [];
          this.onmessage(text);
        }
      }
    }
  }

  frame(opcode, payload) {
    const mask = randomBytes(4);
    const n = payload.length;
    // FIN and the opcode, then "masked" and the length in 7, 16 or 64 bits.
    let head;
    if (n < 126) {
      head = Buffer.from([0x80 | opcode, 0x80 | n]);
    } else if (n < 65536) {
      head = Buffer.from([0x80 | opcode, 0x80 | 126, n >> 8, n & 0xff]);
    } else {
      head = Buffer.alloc(10);
      head[0] = 0x80 | opcode;
      head[1] = 0x80 | 127;
      head.writeBigUInt64BE(BigInt(n), 2);
    }
    const body = Buffer.from(payload);
    for (let i = 0; i < n; ++i) body[i] ^= mask[i & 3];
    this.socket.write(Buffer.concat([head, mask, body]));
  }

  send(text) { this.frame(0x1, Buffer.from(text, 'utf8')); }
  close() { this.socket.destroy(); }
}

// --- the browser ---------------------------------------------------------------

// Starts firefox-esr headless on a fresh profile and opens a BiDi session
// that listens to the logs (page errors, console errors and warnings) and the
// requests of every page.
export async function launchFirefox({ executable = FIREFOX } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'scenetree-firefox-'));
  // The remote agent sets its recommended test preferences itself; these
  // keep the browser from asking anything of the network on its own.
  writeFileSync(join(profile, 'user.js'), [
    'user_pref("app.update.disabledForTesting", true);',
    'user_pref("browser.shell.checkDefaultBrowser", false);',
    'user_pref("datareporting.policy.dataSubmissionEnabled", false);',
    'user_pref("toolkit.telemetry.reportingpolicy.firstRun", false);',
    'user_pref("network.captive-portal-service.enabled", false);',
    'user_pref("network.connectivity-service.enabled", false);',
    'user_pref("browser.safebrowsing.malware.enabled", false);',
    'user_pref("browser.safebrowsing.phishing.enabled", false);',
    '',
  ].join('\n'));
  // Port 0: the agent takes a free port and says which on stderr.
  const args = ['--headless', '--no-remote', '--remote-debugging-port=0', '--profile', profile, 'about:blank'];
  const child = spawn(executable, args, {
    env: { ...process.env, MOZ_CRASHREPORTER_DISABLE: '1', MOZ_HEADLESS: '1' },
    stdio: ['ignore', 'ignore', 'pipe'],
  });
  let log = '';
  const started = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`firefox-esr did not start its remote agent:\n${log}`)), 60000);
    const read = (chunk) => {
      log += chunk;
      const found = /WebDriver BiDi listening on (ws:\/\/\S+)/.exec(log);
      if (found) {
        clearTimeout(timer);
        child.stderr.off('data', read);
        child.stderr.resume();  // the rest of its log is not needed
        resolve(found[1]);
      }
    };
    child.stderr.on('data', read);
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`firefox-esr ended (${code}):\n${log}`)); });
  });
  let browser;
  try {
    const socket = await connect(`${await started}/session`);
    browser = new Browser(socket, child, profile);
    const { capabilities } = await browser.send('session.new', { capabilities: {} });
    browser.version = capabilities.browserVersion;
    await browser.send('session.subscribe', { events: ['log.entryAdded', 'network.beforeRequestSent'] });
  } catch (error) {
    if (browser) await browser.close();
    else {
      child.kill('SIGKILL');
      rmSync(profile, { recursive: true, force: true });
    }
    throw error;
  }
  return browser;
}

class Browser {
  constructor(socket, child, profile) {
    this.socket = socket;
    this.child = child;
    this.profile = profile;
    this.next = 0;
    this.waiting = new Map();
    this.pages = new Map();  // context id -> Page, for its events
    socket.onmessage = (text) => this.receive(JSON.parse(text));
    socket.onclose = () => {
      for (const { reject } of this.waiting.values()) reject(new Error('the BiDi connection closed'));
      this.waiting.clear();
    };
  }

  send(method, params = {}) {
    const id = ++this.next;
    this.socket.send(JSON.stringify({ id, method, params }));
    return new Promise((resolve, reject) => this.waiting.set(id, { resolve, reject, method }));
  }

  receive(message) {
    if (message.id !== undefined && this.waiting.has(message.id)) {
      const { resolve, reject, method } = this.waiting.get(message.id);
      this.waiting.delete(message.id);
      if (message.type === 'error') reject(new Error(`${method}: ${message.error}: ${message.message}`));
      else resolve(message.result);
      return;
    }
    if (message.type !== 'event') return;
    const { method, params } = message;
    if (method === 'log.entryAdded') {
      const page = this.pages.get(params.source?.context);
      if (page && (params.type === 'javascript' || params.level === 'error' || params.level === 'warn'))
        page.problems.push(`${params.type} ${params.level}: ${params.text}`);
    } else if (method === 'network.beforeRequestSent') {
      this.pages.get(params.context)?.requests.push(params.request.url);
    }
  }

  // A new tab of the given viewport.
  async newPage({ width = 1300, height = 950 } = {}) {
    const { context } = await this.send('browsingContext.create', { type: 'tab' });
    const page = new Page(this, context);
    this.pages.set(context, page);
    await page.setViewport(width, height);
    return page;
  }

  async close() {
    try {
      await Promise.race([this.send('browser.close'), new Promise((resolve) => setTimeout(resolve, 5000))]);
    } catch { /* the connection ends with the browser */ }
    this.socket.close();
    if (this.child.exitCode === null) {
      const exited = new Promise((resolve) => this.child.once('exit', resolve));
      await Promise.race([exited, new Promise((resolve) => setTimeout(resolve, 5000))]);
      if (this.child.exitCode === null) this.child.kill('SIGKILL');
    }
    rmSync(this.profile, { recursive: true, force: true });
  }
}

// Key values of the WebDriver specification's keyboard table.
export const KEYS = { ArrowLeft: '\uE012', ArrowRight: '\uE014', Home: '\uE011', End: '\uE010', Enter: '\uE007' };

class Page {
  constructor(browser, context) {
    this.browser = browser;
    this.context = context;
    this.problems = [];  // uncaught errors, console errors and warnings
    this.requests = [];  // every URL the page asked for
  }

  send(method, params) { return this.browser.send(method, { context: this.context, ...params }); }

  setViewport(width, height) { return this.send('browsingContext.setViewport', { viewport: { width, height } }); }

  async goto(url) { await this.send('browsingContext.navigate', { url, wait: 'complete' }); }

  // The value of a JavaScript expression in the page (awaited; through JSON,
  // so plain data only).
  async evaluate(expression) {
    const answer = await this.browser.send('script.evaluate', {
      expression: `(async () => JSON.stringify(await (${expression})))()`,
      target: { context: this.context }, awaitPromise: true, resultOwnership: 'none',
    });
    if (answer.type === 'exception') throw new Error(`${expression}: ${answer.exceptionDetails.text}`);
    return answer.result.type === 'undefined' ? undefined : JSON.parse(answer.result.value);
  }

  async waitFor(expression, timeout = 30000) {
    const end = Date.now() + timeout;
    while (!(await this.evaluate(expression))) {
      if (Date.now() > end) throw new Error(`waited ${timeout} ms for ${expression}`);
      await new Promise((resolve) => setTimeout(resolve, 50));
    }
  }

  // The element's box in the viewport, after scrolling it into view.
  box(selector) {
    return this.evaluate(`(() => {
      const e = document.querySelector(${JSON.stringify(selector)});
      if (!e) return null;
      e.scrollIntoView({ block: 'center', inline: 'center' });
      const r = e.getBoundingClientRect();
      return { x: r.x, y: r.y, width: r.width, height: r.height };
    })()`);
  }

  pointer(actions) {
    return this.send('input.performActions', {
      actions: [{ type: 'pointer', id: 'mouse', parameters: { pointerType: 'mouse' }, actions }],
    });
  }

  // A real drag: press on the element's centre, move in steps, release.
  async drag(selector, dx, dy) {
    const b = await this.box(selector);
    if (!b) throw new Error(`${selector} is not on the page`);
    const x = Math.round(b.x + b.width / 2);
    const y = Math.round(b.y + b.height / 2);
    const moves = [];
    for (let i = 1; i <= 8; ++i) {
      const to = { x: Math.round(x + (dx * i) / 8), y: Math.round(y + (dy * i) / 8) };
      moves.push({ type: 'pointerMove', ...to, duration: 16 });
    }
    await this.pointer([{ type: 'pointerMove', x, y }, { type: 'pointerDown', button: 0 }, ...moves,
      { type: 'pointerUp', button: 0 }]);
    // The last rebuild waits for an animation frame.
    await this.evaluate('new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve)))');
  }

  async click(selector) {
    const b = await this.box(selector);
    if (!b) throw new Error(`${selector} is not on the page`);
    const x = Math.round(b.x + b.width / 2);
    const y = Math.round(b.y + b.height / 2);
    await this.pointer([{ type: 'pointerMove', x, y }, { type: 'pointerDown', button: 0 },
      { type: 'pointerUp', button: 0 }]);
  }

  async press(key) {
    const value = KEYS[key] ?? key;
    await this.send('input.performActions', {
      actions: [{ type: 'key', id: 'keyboard', actions: [{ type: 'keyDown', value }, { type: 'keyUp', value }] }],
    });
  }

  // A form control set as a user leaves it: the value, then its events.
  choose(selector, value) {
    return this.evaluate(`(() => {
      const e = document.querySelector(${JSON.stringify(selector)});
      e.value = ${JSON.stringify(value)};
      e.dispatchEvent(new Event('input', { bubbles: true }));
      e.dispatchEvent(new Event('change', { bubbles: true }));
      return e.value;
    })()`);
  }

  text(selector) { return this.evaluate(`document.querySelector(${JSON.stringify(selector)})?.textContent`); }

  // A PNG of the viewport.
  async screenshot() {
    const { data } = await this.send('browsingContext.captureScreenshot', { origin: 'viewport' });
    return Buffer.from(data, 'base64');
  }

  async close() {
    await this.send('browsingContext.close');
    this.browser.pages.delete(this.context);
  }
}
