// Sharing: the URL hash holds the whole race, `#<scenario link>&<page options>`. The scenario
// link (`v1.…`, decoded strictly in wasm) is what `overtake run --link` replays; the options
// after `&` are the page's view and time cursor, validated here. "Copy link" puts the address
// on the clipboard; back / forward (and an edited hash) reopen the link they lead to.

/** The page options a link may carry: toggles are 0 or 1, `at` is a step count, `compare` the
 * ghost's mode, `hide` a list of control groups (a classroom link), `policy` an id. */
const TOGGLES = ['follow', 'infeasible', 'raceline'];
/** Largest time cursor a link may ask for, steps (about 2 h of racing); larger is clamped. */
export const MAX_AT_STEPS = 20000;
/** The ghost modes a link may carry (`&compare=ag`); a custom ghost's weights are not in it. */
export const COMPARE_MODES = ['nr', 'ag', 'cd', 'rl'];
/** The control groups a classroom link may hide (`&hide=mode,scenario`). */
export const HIDEABLE = ['track', 'mode', 'compare', 'scenario'];
/** Longest lookahead a link's `shield` option may ask for, s (the wasm side's limit too). */
export const MAX_SHIELD_S = 10;
/** The policy id a link records in mode RL: the shipped file, or one only this browser has. */
const SHIPPED_POLICY = 'shipped';

/** `text` (an address, a hash or a bare link) split into its scenario link and option text. */
export function splitPageLink(text) {
  const hash = text.includes('#') ? text.slice(text.indexOf('#') + 1) : text;
  const cut = hash.indexOf('&');
  return cut < 0 ? [hash, ''] : [hash.slice(0, cut), hash.slice(cut + 1)];
}

/**
 * The page options in `text` (`follow=1&at=120`) as `{follow, infeasible, raceline, at,
 * compare, hide, policy, shield}` (absent keys absent). Throws on an unknown key, a repeated one or a bad value, with a
 * message naming the option; `at` above the limit is clamped to it.
 */
export function parseOptions(text) {
  const options = {};
  if (text === '') return options;
  for (const part of text.split('&')) {
    const eq = part.indexOf('=');
    const key = eq < 0 ? part : part.slice(0, eq);
    const value = eq < 0 ? '' : part.slice(eq + 1);
    const shown = value.length > 24 ? `${value.slice(0, 24)}…` : value;
    if (Object.hasOwn(options, key)) throw new Error(`link option \`${key}\` is given twice`);
    if (TOGGLES.includes(key)) {
      if (value !== '0' && value !== '1') throw new Error(`link option \`${key}\`: \`${shown}\` must be 0 or 1`);
      options[key] = value === '1';
    } else if (key === 'at') {
      if (!/^\d{1,9}$/.test(value)) {
        throw new Error(`link option \`at\`: \`${shown}\` must be a whole number of steps, 0 to ${MAX_AT_STEPS}`);
      }
      options.at = Math.min(Number(value), MAX_AT_STEPS);
    } else if (key === 'compare') {
      if (!COMPARE_MODES.includes(value)) {
        throw new Error(`link option \`compare\`: \`${shown}\` must be one of ${COMPARE_MODES.join(', ')}`);
      }
      options.compare = value;
    } else if (key === 'hide') {
      const groups = value === '' ? [] : value.split(',');
      const bad = groups.find((g) => !HIDEABLE.includes(g));
      if (bad !== undefined) {
        throw new Error(`link option \`hide\`: \`${bad.slice(0, 24)}\` is not a control group (${HIDEABLE.join(', ')})`);
      }
      options.hide = [...new Set(groups)];
    } else if (key === 'shield') {
      const seconds = /^\d{1,2}(\.\d{1,3})?$/.test(value) ? Number(value) : NaN;
      if (!(seconds > 0 && seconds <= MAX_SHIELD_S)) {
        throw new Error(`link option \`shield\`: \`${shown}\` must be a lookahead in seconds, above 0 and at most ${MAX_SHIELD_S}`);
      }
      options.shield = seconds;
    } else if (key === 'policy') {
      if (!/^[a-z]{1,16}$/.test(value)) throw new Error(`link option \`policy\`: \`${shown}\` is not a policy id`);
      options.policy = value;
    } else {
      throw new Error(`link option \`${key.slice(0, 24)}\` is unknown (known: ${[...TOGGLES, 'at', 'compare', 'hide', 'policy', 'shield'].join(', ')})`);
    }
  }
  return options;
}

/** The scenario link without its mode: what tells a new race from a weight change. */
const withoutMode = (link) => link.replace(/;mode=[^;]*/, '');

/**
 * Wires sharing. `page` gives what it acts on: `sandbox`, `$`, `Sandbox` (for the static link
 * decoder), `tracks` (the index entries), `selectTrack(file)`, `view` (`{follow, infeasible,
 * raceline, hidden}` getters and `set(options)`), `controls` (`showMode(name)`), `race` (the race
 * controls), `compare()` / `setCompare(name)` (the ghost's mode, '' off), `policyId()`,
 * `shippedPolicies` (their ids), `useShippedPolicy(id)` (→ `{ok, error}`), `setShield(seconds)`
 * (0: off) and `banner`
 * (`{show, clear}`). Returns `{open(text), address(at), note()}`: `note()` after every step or
 * rebuild keeps the address in step with the race.
 */
export function setupShare(page) {
  const { sandbox, $, banner } = page;
  const button = $('copy-link');
  const feedback = $('copy-feedback');
  let opening = false;
  let shownTimer = 0;

  /** Whether policy id `id` (undefined: none) is a shipped policy other than the loaded one. */
  const isOtherShippedPolicy = (id) => id !== undefined && page.shippedPolicies.includes(id) && id !== page.policyId();

  /** The current race as a page address hash, with the time cursor when `at` is a step. */
  const hash = (at = null) => {
    const link = sandbox.scenarioLink();
    if (!link) return '';
    const v = page.view;
    const parts = [link, `follow=${+v.follow()}`, `infeasible=${+v.infeasible()}`, `raceline=${+v.raceline()}`];
    const ghost = page.compare();
    if (COMPARE_MODES.includes(ghost)) parts.push(`compare=${ghost}`);
    const hidden = v.hidden();
    if (hidden.length > 0) parts.push(`hide=${hidden.join(',')}`);
    const rl = sandbox.policyState();
    if (rl?.active) parts.push(`policy=${page.policyId()}`);
    if (rl?.active && rl.shield_s != null) parts.push(`shield=${rl.shield_s}`);
    if (at !== null) parts.push(`at=${at}`);
    return `#${parts.join('&')}`;
  };
  const address = (at = null) => `${location.origin}${location.pathname}${hash(at)}`;

  /** Keeps the address bar on the race: a new scenario is a history entry, the rest replaces. */
  const note = () => {
    if (opening) return;
    const next = hash();
    if (!next || next === location.hash) return;
    const [current] = splitPageLink(location.hash);
    const [upcoming] = splitPageLink(next);
    if (location.hash && withoutMode(current) !== withoutMode(upcoming)) history.pushState(null, '', next);
    else history.replaceState(null, '', next);
  };

  /** Opens page link `text`: the track it names (a shipped one is loaded), its race, view and
   * time cursor. Throws with a message naming the field or option; the race is then unchanged
   * unless the track had to change. */
  const open = async (text) => {
    const [link, optionText] = splitPageLink(text);
    const options = parseOptions(optionText);
    const id = page.Sandbox.linkTrack(link);
    opening = true;
    try {
      if (id !== sandbox.trackId()) {
        const entry = page.tracks.find((t) => t.file === `${id}.json`);
        if (!entry) {
          throw new Error(`link field \`t\`: track \`${id}\` is not a shipped track; open its file, then the link again`);
        }
        if (!(await page.selectTrack(entry.file))) throw new Error(`link field \`t\`: track \`${id}\` did not load`);
      }
      // A shipped policy the link names replaces the loaded one first: the race replays with it.
      if (isOtherShippedPolicy(options.policy)) {
        const loaded = await page.useShippedPolicy(options.policy);
        if (!loaded.ok) throw new Error(`link option \`policy\`: \`${options.policy}\` did not load: ${loaded.error}`);
      }
      // The shield is part of the replay: a link without one races without it.
      page.setShield(options.shield ?? 0);
      const mode = sandbox.openLink(link);
      page.controls.showMode(mode);
      page.view.set(options);
      page.race.trackLoaded();
      // The ghost as the link has it (none when it names none), caught up before `at`.
      if (!page.setCompare(options.compare ?? '')) throw new Error(`link option \`compare\`: the ghost could not be built`);
      if (options.policy !== undefined && mode === 'rl' && options.policy !== page.policyId()) {
        banner.show(`This link was made with policy "${options.policy}"; it replays with the policy loaded here.`);
      }
      if (options.at !== undefined) await page.race.runTo(options.at);
    } finally {
      opening = false;
    }
    history.replaceState(null, '', hash(options.at ?? null));
    return sandbox.raceState();
  };

  /** Whether option text `text` changes how the race runs: a shipped policy other than the
   * loaded one, or another shield (bad options count as no: they are reported when the scenario
   * changes). */
  const changesRace = (text) => {
    try {
      const options = parseOptions(text);
      const shield = sandbox.policyState()?.shield_s ?? undefined;
      return isOtherShippedPolicy(options.policy) || options.shield !== shield;
    } catch {
      return false;
    }
  };

  // The same race's address with only the view changed is not reopened; a new scenario, a
  // shipped policy other than the loaded one, or another shield, is.
  const reopen = async () => {
    const [link, optionText] = splitPageLink(location.hash);
    if (!link || (link === sandbox.scenarioLink() && !changesRace(optionText))) return;
    try {
      await open(location.hash);
      banner.clear();
    } catch (error) {
      banner.show(`Link not opened: ${error.message ?? error}`);
    }
  };
  window.addEventListener('popstate', reopen);
  window.addEventListener('hashchange', reopen);

  const say = (text) => {
    feedback.textContent = text;
    clearTimeout(shownTimer);
    shownTimer = setTimeout(() => {
      feedback.textContent = '';
    }, 4000);
  };
  button.addEventListener('click', async () => {
    const state = sandbox.raceState();
    const url = address(state ? state.step : null);
    history.replaceState(null, '', url);
    try {
      await navigator.clipboard.writeText(url);
      say('Link copied');
    } catch {
      // No clipboard (an insecure origin, or permission refused): the address bar has it.
      say('Copy the address bar: it holds the link');
    }
  });

  return { open, address, hash, note };
}
