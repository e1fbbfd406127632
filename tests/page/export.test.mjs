// Data out: the trace the page exports after a run is the same text, byte for byte, as the one
// `overtake run --link <its link> --trace` writes natively, as CSV and as JSON.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { BIN, ROOT, openPage, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();

/** Clicks `selector` and returns the downloaded file's name and text. */
async function downloaded(page, selector) {
  const [file] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  const path = await file.path();
  return { name: file.suggestedFilename(), text: readFileSync(path, 'utf8') };
}

test('the exported trace equals the native one for the same link, as CSV and JSON', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  await page.evaluate(() => window.overtake.setMode('cd'));
  await page.evaluate(() => window.overtake.setScenario({ kind: 'reactive', gap: 35, offset: 1, seed: 9 }));
  const run = await page.evaluate(() => window.overtake.runToEnd());
  const link = await page.evaluate(() => window.overtake.link());
  const csv = await downloaded(page, '#export-csv');
  const json = await downloaded(page, '#export-json');
  assert.equal(csv.name, `overtake-yas_marina-${run.digest}.csv`);
  assert.equal(json.name, `overtake-yas_marina-${run.digest}.json`);
  const dir = mkdtempSync(join(tmpdir(), 'overtake-trace-'));
  try {
    for (const [ext, page_] of [['csv', csv], ['json', json]]) {
      const out = join(dir, `native.${ext}`);
      const cli = JSON.parse(execFileSync(BIN, ['run', '--link', link, '--trace', out, '--json'], { cwd: ROOT, encoding: 'utf8' }));
      assert.equal(cli.digest, run.digest);
      assert.equal(page_.text, readFileSync(out, 'utf8'), `${ext} traces differ`);
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  // One row per car per step, the header first.
  const rows = csv.text.trim().split('\n');
  assert.ok(rows.length > 2 * run.step, `${rows.length} rows for ${run.step} steps`);
  assert.match(rows[0], /^time_s,car,/);
  assert.deepEqual(errors, []);
  await page.close();
});
