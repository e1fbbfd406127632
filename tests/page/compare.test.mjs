// Compare (the paper's Figure 1): a ghost ego in another mode on the same scenario and seed is
// stepped with the race, drawn under it in violet, and its metrics stand beside the race's. The
// ghost is exactly that mode's own race: its digest equals a race run in that mode directly.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { SCREENSHOTS, colourDistance, openPage, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();

/** The view canvas pixel at CSS point `[x, y]`. */
const pixelAt = (page, [x, y]) =>
  page.evaluate(([cx, cy]) => {
    const canvas = document.getElementById('view');
    const dpr = canvas.width / canvas.clientWidth;
    return Array.from(canvas.getContext('2d').getImageData(Math.round(cx * dpr), Math.round(cy * dpr), 1, 1).data.slice(0, 3));
  }, [x, y]);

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
  const withGhost = await pixelAt(page, at);
  await page.screenshot({ path: join(SCREENSHOTS, 'compare-ghost.png') });
  assert.equal(await o(() => window.overtake.setCompare('')), true);
  await o(() => window.overtake.setFollow(true));
  const without = await pixelAt(page, at);
  assert.ok(colourDistance(withGhost, without) > 25, `ghost pixel ${withGhost} vs ${without}`);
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
