// The car drives with the planner; mode and sliders re-plan the step; hover explains a candidate.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { SCREENSHOTS, canvasProbe, openPage, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();

const status = (page) => page.evaluate(() => window.overtake.status());

test('the race advances in real time', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  const [t0, steps0, s0] = await status(page);
  await page.waitForTimeout(1500);
  const [t1, steps1, s1, , v] = await status(page);
  assert.ok(steps1 >= steps0 + 3, `steps ${steps0} -> ${steps1}`);
  assert.ok(Math.abs(t1 - 0.35 * steps1) < 1e-9 && t1 > t0);
  assert.ok(s1 > s0 + 3 * 0.35 * 20, `s ${s0} -> ${s1} at ${v} m/s`);
  assert.match(await page.textContent('#status'), /feasible/);
  await page.evaluate(() => window.overtake.pause());
  await page.screenshot({ path: join(SCREENSHOTS, 'planner-fan.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('changing the mode or a slider re-plans the current step', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  // From NR (the page starts in RL, whose choice may already be CD).
  await page.selectOption('#mode', 'nr');
  const snapshot = async () =>
    page.evaluate(() => {
      const o = window.overtake;
      const chosen = o.chosenCandidate();
      return { steps: o.status()[1], chosen, info: o.candidateInfo(chosen), path: o.chosenTrajectory() };
    });
  const nr = await snapshot();
  const nrPixels = await canvasProbe(page, []);
  await page.selectOption('#mode', 'cd');
  const cd = await snapshot();
  const cdPixels = await canvasProbe(page, []);
  assert.equal(cd.steps, nr.steps, 'the same step was re-planned, not advanced');
  assert.deepEqual(await page.evaluate(() => window.overtake.weights()), [1, 1, 1, 1, 100]);
  assert.notEqual(cd.info[5], nr.info[5], 'the chosen total changes with the weights');
  assert.notEqual(cdPixels.hash, nrPixels.hash, 'the fan is redrawn');
  // Drag the w_v slider to its top (1e9): speed tracking dominates every other term.
  await page.$eval('#w-v', (el) => {
    el.value = el.max;
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  assert.equal(await page.inputValue('#mode'), 'custom');
  const weights = await page.evaluate(() => window.overtake.weights());
  assert.ok(Math.abs(weights[1] / 1e9 - 1) < 1e-9, `w_v ${weights[1]}`);
  const custom = await snapshot();
  const customPixels = await canvasProbe(page, []);
  assert.notEqual(customPixels.hash, cdPixels.hash);
  assert.ok(custom.info[1] > 1e3 * cd.info[1] || custom.chosen !== cd.chosen, 'the speed term now dominates');
  assert.deepEqual(errors, []);
  await page.close();
});

test('hovering a candidate shows its five cost terms', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  const chosen = await page.evaluate(() => window.overtake.chosenCandidate());
  const [x, y] = await page.evaluate((c) => window.overtake.candidatePointPx(c, 20), chosen);
  const box = await page.locator('#view').boundingBox();
  const dpr = await page.evaluate(() => window.devicePixelRatio);
  await page.mouse.move(box.x + x / dpr, box.y + y / dpr);
  await page.waitForSelector('#tooltip:not([hidden])');
  const text = await page.textContent('#tooltip');
  for (const name of ['w_rl', 'w_v', 'w_a', 'w_pr', 'w_c', 'total']) assert.match(text, new RegExp(name));
  assert.match(text, /^chosen trajectory/);
  await page.screenshot({ path: join(SCREENSHOTS, 'planner-hover.png') });
  await page.mouse.move(box.x + 2, box.y + 2);
  await page.waitForSelector('#tooltip', { state: 'hidden' });
  assert.deepEqual(errors, []);
  await page.close();
});

test('bad weights are refused with a message and change nothing', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  const before = await page.evaluate(() => window.overtake.weights());
  const message = await page.evaluate(() => {
    try {
      window.overtake.setWeights([1, 1, -3, 1, 1]);
      return 'accepted';
    } catch (error) {
      return error.message;
    }
  });
  assert.match(message, /weight w_a is -3/);
  assert.deepEqual(await page.evaluate(() => window.overtake.weights()), before);
  assert.deepEqual(errors, []);
  await page.close();
});
