// Opens a mathchan report in headless Chromium and prints what a test needs as JSON:
// console errors, network requests, canvases and their drawn pixels, the Measure tables before
// and after selecting a window, and a screenshot.
//   node check_report.cjs REPORT.html SCREENSHOT.png [FROM TO]
'use strict';
const path = require('path');
const fs = require('fs');
const os = require('os');

const modules = process.env.MATHCHAN_NODE_MODULES;
const { chromium } = require(path.join(modules, 'playwright-core'));

async function main() {
  const [report, screenshot, from, to] = process.argv.slice(2);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'mathchan-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.MATHCHAN_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1280, height: 900 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--no-first-run'],
  });
  const result = { consoleErrors: [], pageErrors: [], requests: [] };
  try {
    const page = await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') result.consoleErrors.push(m.text()); });
    page.on('pageerror', (e) => result.pageErrors.push(String(e)));
    await page.route('**/*', (route) => {
      const url = route.request().url();
      if (url.startsWith('file:')) return route.continue();
      result.requests.push(url);
      return route.abort();
    });
    await page.goto('file://' + path.resolve(report), { waitUntil: 'load' });
    await page.waitForFunction(() => window.mathchanReport !== undefined, null, { timeout: 20000 });
    Object.assign(result, await page.evaluate(() => {
      const canvases = Array.from(document.querySelectorAll('canvas'));
      const inked = canvases.map((c) => {
        const ctx = c.getContext('2d');
        const d = ctx.getImageData(0, 0, c.width, c.height).data;
        let n = 0;
        for (let i = 3; i < d.length; i += 4) if (d[i] !== 0) n++;
        return n;
      });
      const r = window.mathchanReport;
      const logs = [];
      for (let i = 0; i < r.logs; i++) {
        logs.push({ plots: r.plots(i), window: r.window(i), source: r.source(i),
                    measure: r.measure(i) });
      }
      return {
        title: document.title,
        canvases: canvases.length,
        inkedPixels: inked,
        logs,
        verdicts: Array.from(document.querySelectorAll('.verdict')).map((e) => e.textContent),
        checkResults: Array.from(document.querySelectorAll('table.checks .result'))
          .map((e) => e.textContent),
        hashes: Array.from(document.querySelectorAll('.hash')).map((e) => e.textContent),
        text: document.body.innerText.slice(0, 20000),
      };
    }));
    if (from !== undefined && to !== undefined) {
      await page.evaluate(([a, b]) => window.mathchanReport.setWindow(0, a, b),
                          [Number(from), Number(to)]);
      result.selected = await page.evaluate(() => ({
        window: window.mathchanReport.window(0),
        source: window.mathchanReport.source(0),
        measure: window.mathchanReport.measure(0),
        tableRows: document.querySelectorAll('#log-0 table.measure tbody tr').length,
      }));
    }
    await page.screenshot({ path: screenshot, fullPage: false });
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  process.stdout.write(JSON.stringify(result));
}

main().catch((e) => {
  process.stderr.write(String(e && e.stack ? e.stack : e) + '\n');
  process.exit(1);
});
