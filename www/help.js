// The help overlay: every key and gesture of the page, opened with ? (or the ? button) and
// closed with Escape, the Close button or a click beside the card. No key fires while typing.

/** The shortcuts the page has, as [keys, what they do]. */
export const SHORTCUTS = [
  ['Space', 'play / pause'],
  ['← →', 'one step back / forward through the recorded race (paused)'],
  ['+  −', 'zoom in / out about the centre'],
  ['0', 'back to the fitted view'],
  ['Wheel', 'zoom about the pointer'],
  ['Drag', 'pan the view'],
  ['Double-click', 'back to the fitted view'],
  ['Hover', 'a candidate’s five cost terms'],
  ['?', 'this help'],
  ['Escape', 'close this help'],
];

/** True when a key event comes from a text field, a select or a textarea. */
export const typing = (event) => Boolean(event.target.closest?.('input, textarea, select'));

/** Wires the overlay; returns `{open(), close(), isOpen()}`. */
export function setupHelp($) {
  const overlay = $('help');
  const list = $('help-keys');
  for (const [keys, what] of SHORTCUTS) {
    const dt = document.createElement('dt');
    const kbd = document.createElement('kbd');
    kbd.textContent = keys;
    dt.append(kbd);
    const dd = document.createElement('dd');
    dd.textContent = what;
    list.append(dt, dd);
  }
  let opener = null;
  const open = () => {
    opener = document.activeElement;
    overlay.hidden = false;
    $('help-close').focus();
  };
  const close = () => {
    overlay.hidden = true;
    opener?.focus?.();
  };
  $('help-button').addEventListener('click', open);
  $('help-close').addEventListener('click', close);
  overlay.addEventListener('click', (event) => {
    if (event.target === overlay) close();
  });
  window.addEventListener('keydown', (event) => {
    if (!overlay.hidden && event.key === 'Escape') {
      event.preventDefault();
      close();
    } else if (event.key === '?' && !typing(event)) {
      event.preventDefault();
      if (overlay.hidden) open();
      else close();
    }
  });
  return { open, close, isOpen: () => !overlay.hidden };
}
