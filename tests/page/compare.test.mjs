// Compare (the paper's Figure 1): a ghost ego in another mode on the same scenario and seed is
// stepped with the race, drawn under it in violet, and its metrics stand beside the race's. The
// ghost is exactly that mode's own race: its digest equals a race run in that mode directly.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { SCREENSHOTS, colourDistance, openPage, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();

/**
 * The view canvas pixels within `r` CSS px of CSS point `[x, y]`, each `[r, g, b]`, row by row. A
 * block rather than one pixel: at this zoom a car is a few pixels, and the race's own cars, drawn
 * over the ghost, may cover its centre (a white outline) while the rest of it shows.
 */
const pixelsAround = (page, [x, y], r) =>
  page.evaluate(([cx, cy, cr]) => {
    const canvas = document.getElementById('view');
    const dpr = canvas.width / canvas.clientWidth;
    const half = Math.max(1, Math.round(cr * dpr));
    const side = 2 * half + 1;
    const data = canvas.getContext('2d').getImageData(Math.round(cx * dpr) - half, Math.round(cy * dpr) - half, side, side).data;
    const out = [];
    for (let i = 0; i < data.length; i += 4) out.push([data[i], data[i + 1], data[i + 2]]);
    return out;
  }, [x, y, r]);

test('a ghost in another mode runs beside the race, drawn and measured side by side', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const o = (fn, arg) => page.evaluate(fn, arg);
  await o(() => window.overtake.pause());
  await o(() => window.overtake.setMode('nr'));
  await o(() => window.overtake.setScenario({ kind: 'reactive', gap: 30, offset: 0, seed: 4 }));
  assert.equal(await o(() => window.overtake.setCompare('ag')), true);
  assert.equal((await o(() => window.overtake.compareMetrics())).mode, 'ag');
  for (let k = 0; k < 30; k += 1) await o(() => window.overtake.stepOnce());
  const race = await o(() => window.overtake.metrics());
  const ghost = await o(() => window.overtake.compareMetrics());
  assert.equal(ghost.step, 30);
  assert.equal(race.step, 30);
  assert.notEqual(ghost.digest, race.digest, 'AG and NR drive differently');
  assert.match(await page.textContent('#metrics'), /Ghost · AG/);
  assert.equal(await page.textContent('[data-ghost-metric="digest"]'), ghost.digest);
  assert.equal(await page.isVisible('[data-ghost-metric="digest"]'), true);

  // Drawn: the canvas at the ghost ego differs from the same view without the ghost.
  await o(() => window.overtake.setFollow(true));
  const at = await o(() => window.overtake.ghostProbe());
  assert.equal(at.length, 2);
  const withGhost = await pixelsAround(page, at, 2);
  await page.screenshot({ path: join(SCREENSHOTS, 'compare-ghost.png') });
  assert.equal(await o(() => window.overtake.setCompare('')), true);
  await o(() => window.overtake.setFollow(true));
  const without = await pixelsAround(page, at, 2);
  const changed = withGhost.filter((p, i) => colourDistance(p, without[i]) > 25).length;
  assert.ok(changed >= 3, `${changed} of ${withGhost.length} pixels around the ghost changed`);
  assert.equal(await page.isVisible('[data-ghost-metric="digest"]'), false);

  // The ghost is the AG race itself: running AG directly for 30 steps gives its digest.
  await o(() => window.overtake.setMode('ag'));
  await o(() => window.overtake.reset());
  for (let k = 0; k < 30; k += 1) await o(() => window.overtake.stepOnce());
  assert.equal((await o(() => window.overtake.state())).digest, ghost.digest);

  // A reset keeps the comparison and starts it again with the race.
  assert.equal(await o(() => window.overtake.setCompare('cd')), true);
  assert.equal((await o(() => window.overtake.compareMetrics())).step, 30, 'a new ghost catches up');
  await o(() => window.overtake.reset());
  assert.equal((await o(() => window.overtake.compareMetrics())).step, 0);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a bad compare mode is refused with a message and the ghost stays off', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  assert.equal(await page.evaluate(() => window.overtake.setCompare('zz')), false);
  assert.match(await page.textContent('#error'), /compare: mode `zz` must be nr, ag, cd, rl or custom/);
  assert.equal(await page.evaluate(() => window.overtake.compareMetrics()), null);
  assert.equal(await page.inputValue('#compare'), '');
  assert.deepEqual(errors, []);
  await page.close();
});
