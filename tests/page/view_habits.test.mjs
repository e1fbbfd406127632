// The view's gestures and the page's habits: wheel zoom keeps the point under the pointer where
// it is, a drag pans by the drag, double-click and 0 reset, + and − zoom, and no key fires while
// typing; ? opens the help overlay and Escape closes it; a classroom link hides the control
// groups it names and a copied link keeps them hidden.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { SCREENSHOTS, openPage, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();

/** Device-pixel edge probe points as [[x, y], ...]. */
const edgePoints = async (page) => {
  const flat = await page.evaluate(() => window.overtake.edgeProbePoints(6));
  return Array.from({ length: flat.length / 2 }, (_, i) => [flat[2 * i], flat[2 * i + 1]]);
};
const camera = (page) => page.evaluate(() => window.overtake.camera());

test('wheel zoom, drag pan, double-click and keys move the view as expected', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  await page.evaluate(() => window.overtake.setFollow(false));
  const box = await page.locator('#view').boundingBox();
  const dpr = 2;
  const at = [box.width * 0.3, box.height * 0.6];
  const before = await edgePoints(page);
  await page.mouse.move(box.x + at[0], box.y + at[1]);
  await page.mouse.wheel(0, -300);
  await page.waitForFunction(() => window.overtake.camera()[0] > 1.01);
  // Chromium reports the wheel in CSS px (150 for 300 device px here): ×exp(150·0.0015).
  const [zoom, panX, panY] = await camera(page);
  assert.ok(zoom > 1.2 && zoom < 1.6, `zoom ${zoom}`);
  // Every point moved away from the pointer by the zoom factor: the pointer's point stayed.
  const after = await edgePoints(page);
  after.forEach(([x, y], i) => {
    const [x0, y0] = before[i];
    const want = [dpr * at[0] + zoom * (x0 - dpr * at[0]), dpr * at[1] + zoom * (y0 - dpr * at[1])];
    assert.ok(Math.hypot(x - want[0], y - want[1]) < 0.5, `point ${i}: ${[x, y]} vs ${want}`);
  });
  // A drag pans by exactly the drag.
  await page.mouse.down();
  await page.mouse.move(box.x + at[0] + 60, box.y + at[1] + 25, { steps: 4 });
  await page.mouse.up();
  const [, px, py] = await camera(page);
  assert.ok(Math.abs(px - panX - 60) < 1e-9 && Math.abs(py - panY - 25) < 1e-9, `pan ${px}, ${py}`);
  const moved = await edgePoints(page);
  moved.forEach(([x, y], i) => {
    assert.ok(Math.hypot(x - after[i][0] - dpr * 60, y - after[i][1] - dpr * 25) < 0.5, `drag point ${i}`);
  });
  await page.screenshot({ path: join(SCREENSHOTS, 'view-zoomed.png') });
  await page.mouse.dblclick(box.x + box.width * 0.55, box.y + box.height * 0.5);
  assert.deepEqual(await camera(page), [1, 0, 0]);
  assert.deepEqual(await edgePoints(page), before);
  // Keys: + zooms about the centre, 0 resets, and nothing happens while typing in a field.
  await page.keyboard.press('+');
  assert.equal((await camera(page))[0], 1.25);
  await page.keyboard.press('0');
  assert.equal((await camera(page))[0], 1);
  await page.focus('#opp-gap');
  await page.keyboard.press('+');
  assert.equal((await camera(page))[0], 1, 'a key typed into a field does not zoom');
  assert.deepEqual(errors, []);
  await page.close();
});

test('? opens the help, Escape closes it, and typing ? into a field does not', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  assert.equal(await page.isVisible('#help'), false);
  await page.keyboard.press('?');
  assert.equal(await page.isVisible('#help'), true);
  const text = await page.textContent('#help');
  for (const key of ['Space', 'Wheel', 'Drag', 'Escape']) assert.match(text, new RegExp(key));
  await page.screenshot({ path: join(SCREENSHOTS, 'help-overlay.png') });
  await page.keyboard.press('Escape');
  assert.equal(await page.isVisible('#help'), false);
  await page.click('#help-button');
  assert.equal(await page.evaluate(() => window.overtake.helpOpen()), true);
  await page.click('#help-close');
  assert.equal(await page.evaluate(() => window.overtake.helpOpen()), false);
  await page.fill('#seed', '');
  await page.type('#seed', '?');
  assert.equal(await page.isVisible('#help'), false);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a classroom link hides the control groups it names, and the copied link keeps them hidden', async () => {
  const { page, errors } = await openPage(env.context, env.url);
  await page.evaluate(() => window.overtake.pause());
  const link = await page.evaluate(() => window.overtake.link());
  await page.evaluate((l) => window.overtake.openLink(`#${l}&hide=mode,scenario`), link);
  assert.equal(await page.isVisible('#mode'), false);
  assert.equal(await page.isVisible('#weights'), false);
  assert.equal(await page.isVisible('#policy-choice'), false, 'the policy is part of the mode');
  assert.equal(await page.isVisible('#scenario-form'), false);
  assert.equal(await page.isVisible('#track-select'), true);
  assert.equal(await page.isVisible('#compare'), true);
  assert.match(await page.evaluate(() => window.overtake.pageLink()), /&hide=mode,scenario(&|$)/);
  const message = await page.evaluate(
    (l) => window.overtake.openLink(`#${l}&hide=mode,secrets`).then(() => 'opened', (e) => e.message),
    link,
  );
  assert.match(message, /link option `hide`: `secrets` is not a control group/);
  await page.evaluate((l) => window.overtake.openLink(`#${l}&hide=`), link);
  assert.equal(await page.isVisible('#mode'), true);
  assert.equal(await page.isVisible('#policy-choice'), true);
  assert.deepEqual(errors, []);
  await page.close();
});
