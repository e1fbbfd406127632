// Bad input while a race runs (issue 8): a tampered link, a broken track CSV through the
// file input and a broken checkpoint through the upload each show an error banner naming the
// problem, and the race keeps its state: the same step, digest (as the metrics panel shows it),
// track, ego position and policy; and it goes on from there as it would have. A click dismisses
// the banner, which otherwise lies over the Train… and Evaluate… buttons.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { SCREENSHOTS, openPage, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();

/** Everything the race is: step, digest (hook and panel), track, ego status, link, policy. */
const snapshot = (page) =>
  page.evaluate(() => {
    const o = window.overtake;
    const [, steps, s, n, v] = o.status();
    return {
      state: o.state(),
      panelDigest: document.querySelector('[data-metric="digest"]')?.textContent ?? null,
      track: o.track().name,
      ego: { steps, s, n, v },
      link: o.link(),
      mode: document.getElementById('mode').value,
      policy: o.policy().name,
    };
  });

const banner = async (page, id) => {
  await page.waitForSelector(`#${id}:not([hidden])`);
  return page.textContent(`#${id}`);
};

test('a broken link, track CSV or checkpoint shows a banner and the race keeps its state', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  for (let k = 0; k < 12; k += 1) await page.evaluate(() => window.overtake.stepOnce());
  const before = await snapshot(page);
  assert.equal(before.state.step, 12);
  assert.equal(before.panelDigest, before.state.digest, 'the metrics panel shows the digest');
  assert.ok(before.ego.s > 0, `ego s ${before.ego.s}`);

  // (1) A tampered link: the mode field no longer names a mode.
  const tampered = `#${before.link.replace(/;mode=[a-z]+;/, ';mode=zz;')}`;
  assert.notEqual(tampered, `#${before.link}`);
  await page.evaluate((hash) => {
    location.hash = hash;
  }, tampered);
  assert.match(await banner(page, 'error'), /^Link not opened: .*mode.*zz/);
  assert.deepEqual(await snapshot(page), before, 'a broken link changed the race');

  // (2) A broken track CSV through "Open CSV/JSON…", the banner dismissed first (a click).
  await page.click('#error');
  assert.equal(await page.isHidden('#error'), true, 'a click dismisses the banner');
  const csv = '# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,5,5\n100,0,5,5\n100,abc,5,5\n0,100,5,5\n';
  await page.setInputFiles('#track-file', { name: 'broken.csv', mimeType: 'text/csv', buffer: Buffer.from(csv) });
  assert.match(await banner(page, 'error'), /broken\.csv, line 4, column y_m/);
  assert.deepEqual(await snapshot(page), before, 'a broken track changed the race');

  // (3) A checkpoint that is not safetensors through the training panel's upload, the panel
  // opened as a user must: the banner lies over the Train… button until dismissed.
  await page.click('#error');
  await page.click('#train-toggle');
  await page.setInputFiles('#train-upload', {
    name: 'broken.safetensors', mimeType: 'application/octet-stream', buffer: Buffer.from('not a checkpoint at all'),
  });
  assert.match(await banner(page, 'train-error'), /^Upload rejected, the current policy stays: broken\.safetensors: corrupt checkpoint/);
  assert.deepEqual(await snapshot(page), before, 'a broken checkpoint changed the race');
  await page.screenshot({ path: join(SCREENSHOTS, 'bad-input-kept-race.png') });

  // The race goes on from where it was, as a fresh page stepping the same race does.
  for (let k = 0; k < 5; k += 1) await page.evaluate(() => window.overtake.stepOnce());
  const after = await page.evaluate(() => window.overtake.state());
  const fresh = await openPage(env.context, env.url);
  await fresh.page.evaluate(() => window.overtake.pause());
  for (let k = 0; k < 17; k += 1) await fresh.page.evaluate(() => window.overtake.stepOnce());
  const reference = await fresh.page.evaluate(() => window.overtake.state());
  assert.equal(after.step, 17);
  assert.equal(after.digest, reference.digest, 'the race went on differently after the bad input');
  assert.deepEqual([errors, fresh.errors], [[], []]);
  await fresh.page.close();
  await page.close();
});
